#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""Checks scripts/lcm_to_mcap.py's output against the LCM log it came from, reading each with
another implementation than the converter's: the log with the lcm package's EventLog, the MCAP
with the mcap package's reader (summary and messages). Checks, for every channel of the log
(but LCM_SELF_TEST, LCM's own start-up check): as
many messages on the MCAP topic, in the same order with the same log times; every SLAM_POSE's
utime, state and position (unpacked here from the LCM bytes by the type's layout) equal the
JSON's, and the tracked ones have a foxglove.PoseInFrame; every RGBD_FRAME's colour and depth
bytes appear in its CHANNEL/color and CHANNEL/depth images. Prints "mcap_check ok N" (N messages)
or the first difference, exit 1.

usage: check_mcap.py LOG MCAP
"""
import base64
import json
import struct
import sys

import lcm
from mcap.reader import make_reader


def main(log_path, mcap_path):
    events = {}
    for e in lcm.EventLog(log_path, 'r'):
        events.setdefault(e.channel, []).append((e.timestamp, bytes(e.data)))
    topics = {}
    with open(mcap_path, 'rb') as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        for schema, channel, m in reader.iter_messages(log_time_order=False):
            topics.setdefault(channel.topic, []).append((schema.name, m.log_time, json.loads(m.data)))
    stats = summary.statistics.channel_message_counts
    by_topic = {c.topic: stats.get(cid, 0) for cid, c in summary.channels.items()}
    n = 0
    events.pop('LCM_SELF_TEST', None)  # LCM's start-up check: not converted
    for ch, evs in sorted(events.items()):
        got = topics.get(ch, [])
        if len(got) != len(evs) or by_topic.get(ch) != len(evs):
            return f'{ch}: {len(evs)} events in the log, {len(got)} messages in the MCAP ' \
                   f'({by_topic.get(ch)} in its summary)'
        for i, ((t, data), (_, log_ns, msg)) in enumerate(zip(evs, got)):
            if log_ns != t * 1000:
                return f'{ch} #{i}: log time {log_ns} ns, the log says {t} us'
            if ch == 'SLAM_POSE':
                utime, _, state = struct.unpack('>qqb', data[8:25])
                pos = list(struct.unpack('>3d', data[25:49]))
                if (msg['utime'], msg['state'], msg['position']) != (utime, state, pos):
                    return f'SLAM_POSE #{i}: {msg} but the log holds utime {utime} state ' \
                           f'{state} position {pos}'
        if ch == 'SLAM_POSE':
            tracked = sum(1 for _, _, m in got if m['state'] in (1, 3))
            poses = topics.get('SLAM_POSE/pose', [])
            if len(poses) != tracked or any(s != 'foxglove.PoseInFrame' for s, _, _ in poses):
                return f'SLAM_POSE/pose: {len(poses)} poses for {tracked} tracked frames'
        if ch == 'RGBD_FRAME':
            for part in ('color', 'depth'):
                images = topics.get(f'RGBD_FRAME/{part}', [])
                if len(images) != len(evs):
                    return f'RGBD_FRAME/{part}: {len(images)} images for {len(evs)} frames'
                for i, ((_, data), (_, _, im)) in enumerate(zip(evs, images)):
                    if base64.b64decode(im['data']) not in data:
                        return f'RGBD_FRAME/{part} #{i}: its bytes are not the frame\'s'
        n += len(evs)
    print(f'mcap_check ok {n}')
    return None


if __name__ == '__main__':
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    err = main(sys.argv[1], sys.argv[2])
    if err:
        print(f'check_mcap: {err}', file=sys.stderr)
        sys.exit(1)
