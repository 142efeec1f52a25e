#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""Converts an LCM log (lcm-logger, run_pipeline.sh's pipeline.lcmlog) into MCAP, which Foxglove,
PlotJuggler, the mcap CLI and ROS 2 tools open.

usage: lcm_to_mcap.py LOG OUT.mcap [--lcmtypes DIR] [--lcm-gen PROGRAM] [--no-images]

Every event becomes an MCAP message (JSON encoding, with a JSON schema made from the .lcm file of
its type): the topic is the LCM channel, log_time the logger's receive time, publish_time the
message's utime when it has one. The type is found by the message's fingerprint, not by its
channel, so renamed channels convert too. Besides the JSON, readable by tools that know nothing of
LCM:
  RGBD_FRAME         the colour and depth images as foxglove.CompressedImage (JPEG colour, PNG
                     depth) or foxglove.RawImage (bgr8, 16UC1) on CHANNEL/color and CHANNEL/depth
                     (the JSON on CHANNEL keeps every other field; --no-images drops the images)
  SLAM_POSE          foxglove.PoseInFrame on CHANNEL/pose (frame "world"), for states with a pose
Byte arrays are base64 in the JSON; floats that are not finite are null. A message no type
matches, or that does not decode to exactly its size, is skipped and counted (LCM_SELF_TEST, the
library's start-up check, is only counted). A log that ends
inside an event (a recording cut short) converts up to it with a warning; a corrupt log (bad
sync word) is an error. The output is written to OUT.mcap.part and renamed when complete.
Needs the Python packages mcap (scripts/setup_deps.sh puts it into build/venv) and lcm-gen
(Debian liblcm-bin). Exit 0 on success, 1 on an error, 2 on bad usage.
"""
import argparse
import base64
import importlib
import io
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile

SYNC = 0xEDA1DA01
SELF_TEST = 'LCM_SELF_TEST'  # each LCM instance's start-up check of udpm://, not data
MAX_EVENT_BYTES = 1 << 30  # an event larger than this is corruption, not a message


class ConvertError(Exception):
    pass


def read_events(path):
    """The events of an LCM log: (event number, timestamp us, channel, data). Raises ConvertError
    for a bad sync word; yields ('truncated', offset) as the last item for a cut-short log."""
    with open(path, 'rb') as f:
        while True:
            offset = f.tell()
            head = f.read(28)
            if not head:
                return
            if len(head) < 28:
                yield ('truncated', offset)
                return
            sync, number, utime, clen, dlen = struct.unpack('>IqqII', head)
            if sync != SYNC:
                raise ConvertError(f'{path}: byte {offset}: not an LCM log event (sync word '
                                   f'0x{sync:08x}, expected 0x{SYNC:08x})')
            if clen > 4096 or dlen > MAX_EVENT_BYTES:
                raise ConvertError(f'{path}: byte {offset}: event {number} declares a channel of '
                                   f'{clen} and data of {dlen} bytes (corrupt log)')
            body = f.read(clen + dlen)
            if len(body) < clen + dlen:
                yield ('truncated', offset)
                return
            try:
                channel = body[:clen].decode('utf-8')
            except UnicodeDecodeError:
                raise ConvertError(f'{path}: byte {offset}: event {number}: channel name is not '
                                   'UTF-8 (corrupt log)')
            yield (number, utime, channel, body[clen:])


# --- the .lcm files: fields of each struct, for the JSON schemas -------------------------------

PRIMITIVE = {
    'int8_t': 'integer', 'int16_t': 'integer', 'int32_t': 'integer', 'int64_t': 'integer',
    'byte': 'integer', 'float': 'number', 'double': 'number', 'boolean': 'boolean',
    'string': 'string',
}


def parse_lcm_file(path):
    """{struct name: [(type, name, dims)]} of one .lcm file (dims: list of sizes or field names)."""
    text = open(path, encoding='utf-8').read()
    text = re.sub(r'/\*.*?\*/', ' ', text, flags=re.S)
    text = re.sub(r'//[^\n]*', ' ', text)
    structs = {}
    for m in re.finditer(r'struct\s+(\w+)\s*\{(.*?)\}', text, flags=re.S):
        fields = []
        for stmt in m.group(2).split(';'):
            stmt = stmt.strip()
            if not stmt or stmt.startswith('const'):
                continue
            fm = re.match(r'([\w.]+)\s+(\w+)\s*((?:\[\s*\w+\s*\]\s*)*)$', stmt)
            if not fm:
                raise ConvertError(f'{path}: cannot read the field "{stmt}"')
            dims = re.findall(r'\[\s*(\w+)\s*\]', fm.group(3))
            fields.append((fm.group(1).split('.')[-1], fm.group(2), dims))
        structs[m.group(1)] = fields
    return structs


def json_schema(name, structs, nested=False):
    """A JSON schema (draft 2020-12) of struct `name`, nested structs inline."""
    props = {}
    for ftype, fname, dims in structs[name]:
        if ftype == 'byte' and dims:
            item = {'type': 'string', 'contentEncoding': 'base64'}
            dims = dims[:-1]
        elif ftype in PRIMITIVE:
            item = {'type': PRIMITIVE[ftype]}
            if item['type'] == 'number':
                item = {'type': ['number', 'null'], 'description': 'null when not finite'}
        elif ftype in structs:
            item = json_schema(ftype, structs, nested=True)
        else:
            raise ConvertError(f'struct {name}: field {fname} has the unknown type {ftype}')
        for _ in dims:
            item = {'type': 'array', 'items': item}
        props[fname] = item
    s = {'type': 'object', 'title': name, 'properties': props}
    if not nested:
        s['$schema'] = 'https://json-schema.org/draft/2020-12/schema'
    return s


def to_json_value(v):
    if isinstance(v, (bytes, bytearray)):
        return base64.b64encode(bytes(v)).decode('ascii')
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, (list, tuple)):
        return [to_json_value(x) for x in v]
    if hasattr(v, '__slots__'):
        return {k: to_json_value(getattr(v, k)) for k in v.__slots__}
    return v


# --- Foxglove's well-known schemas (the fields we fill) -----------------------------------------

TIME = {'type': 'object', 'properties': {'sec': {'type': 'integer'}, 'nsec': {'type': 'integer'}}}
FOXGLOVE = {
    'foxglove.CompressedImage': {
        'type': 'object', 'title': 'foxglove.CompressedImage',
        'properties': {'timestamp': TIME, 'frame_id': {'type': 'string'},
                       'data': {'type': 'string', 'contentEncoding': 'base64'},
                       'format': {'type': 'string'}}},
    'foxglove.RawImage': {
        'type': 'object', 'title': 'foxglove.RawImage',
        'properties': {'timestamp': TIME, 'frame_id': {'type': 'string'},
                       'width': {'type': 'integer'}, 'height': {'type': 'integer'},
                       'encoding': {'type': 'string'}, 'step': {'type': 'integer'},
                       'data': {'type': 'string', 'contentEncoding': 'base64'}}},
    'foxglove.PoseInFrame': {
        'type': 'object', 'title': 'foxglove.PoseInFrame',
        'properties': {'timestamp': TIME, 'frame_id': {'type': 'string'}, 'pose': {
            'type': 'object', 'properties': {
                'position': {'type': 'object', 'properties': {
                    k: {'type': 'number'} for k in 'xyz'}},
                'orientation': {'type': 'object', 'properties': {
                    k: {'type': 'number'} for k in 'xyzw'}}}}}},
}


def stamp(utime):
    return {'sec': utime // 1000000, 'nsec': (utime % 1000000) * 1000}


def image_message(utime, compressed, fmt, width, height, raw_encoding, bytes_per_pixel, data):
    """(schema name, message): a foxglove.CompressedImage of `fmt`, or a foxglove.RawImage."""
    msg = {'timestamp': stamp(utime), 'frame_id': 'camera',
           'data': base64.b64encode(bytes(data)).decode('ascii')}
    if compressed:
        msg['format'] = fmt
        return 'foxglove.CompressedImage', msg
    msg.update(width=width, height=height, encoding=raw_encoding, step=bytes_per_pixel * width)
    return 'foxglove.RawImage', msg


def image_messages(m):
    """(suffix, schema, message) for the colour and depth images of an rgbd_frame_t."""
    color = image_message(m.utime, m.color_encoding == 1, 'jpeg', m.width, m.height, 'bgr8', 3,
                          m.color)
    depth = image_message(m.depth_utime, m.depth_encoding == 1, 'png', m.width, m.height,
                          '16UC1', 2, m.depth)
    return [('color',) + color, ('depth',) + depth]


def pose_message(m):
    if m.state not in (1, 3):  # STATE_OK, STATE_RELOCALISED: the others carry no pose
        return None
    w, x, y, z = m.orientation
    px, py, pz = m.position
    if not all(math.isfinite(v) for v in (w, x, y, z, px, py, pz)):
        return None
    return {'timestamp': stamp(m.utime), 'frame_id': 'world',
            'pose': {'position': {'x': px, 'y': py, 'z': pz},
                     'orientation': {'x': x, 'y': y, 'z': z, 'w': w}}}


def load_types(lcmtypes_dir, lcm_gen, workdir):
    """The generated Python classes {fingerprint bytes: class} and the schemas {name: schema}."""
    files = sorted(os.path.join(lcmtypes_dir, f) for f in os.listdir(lcmtypes_dir)
                   if f.endswith('.lcm'))
    if not files:
        raise ConvertError(f'{lcmtypes_dir}: no .lcm files')
    try:
        r = subprocess.run([lcm_gen, '-p', '--ppath', workdir] + files, capture_output=True,
                           text=True)
    except FileNotFoundError:
        raise ConvertError(f'{lcm_gen} not found (Debian package liblcm-bin)')
    if r.returncode != 0:
        raise ConvertError(f'{lcm_gen} failed: {r.stderr.strip()}')
    structs, package = {}, None
    for path in files:
        structs.update(parse_lcm_file(path))
        pm = re.search(r'package\s+(\w+)\s*;', open(path, encoding='utf-8').read())
        package = package or (pm and pm.group(1))
    sys.path.insert(0, workdir)
    by_fingerprint = {}
    for name in structs:
        cls = getattr(importlib.import_module(f'{package}.{name}'), name)
        by_fingerprint[cls._get_packed_fingerprint()] = cls
    return by_fingerprint, {n: json_schema(n, structs) for n in structs}


def decode_exact(cls, data):
    """The message, or None when it does not decode or leaves bytes over."""
    buf = io.BytesIO(data)
    try:
        if buf.read(8) != cls._get_packed_fingerprint():
            return None
        m = cls._decode_one(buf)
    except (struct.error, ValueError, UnicodeDecodeError, MemoryError, OverflowError):
        return None
    return m if buf.tell() == len(data) else None


def convert(log, out, lcmtypes_dir, lcm_gen, images):
    from mcap.writer import Writer  # noqa: PLC0415 (a clear message when it is missing)

    with tempfile.TemporaryDirectory() as work:
        types, schemas = load_types(lcmtypes_dir, lcm_gen, work)
        part = out + '.part'
        counts, skipped, truncated_at, self_tests = {}, {}, None, 0
        try:
            with open(part, 'wb') as f:
                w = Writer(f)
                w.start(profile='', library='motionslam lcm_to_mcap')
                schema_ids, channel_ids = {}, {}

                def channel(topic, schema_name, schema):
                    if topic not in channel_ids:
                        if schema_name not in schema_ids:
                            schema_ids[schema_name] = w.register_schema(
                                schema_name, 'jsonschema', json.dumps(schema).encode())
                        channel_ids[topic] = w.register_channel(topic, 'json',
                                                                schema_ids[schema_name])
                    return channel_ids[topic]

                def add(topic, schema_name, schema, msg, log_ns, pub_ns, seq):
                    cid = channel(topic, schema_name, schema)
                    w.add_message(cid, log_time=log_ns, publish_time=pub_ns, sequence=seq,
                                  data=json.dumps(msg, allow_nan=False).encode())
                    counts[topic] = counts.get(topic, 0) + 1

                for ev in read_events(log):
                    if ev[0] == 'truncated':
                        truncated_at = ev[1]
                        break
                    number, utime, ch, data = ev
                    if ch == SELF_TEST:
                        self_tests += 1
                        continue
                    cls = types.get(bytes(data[:8]))
                    m = decode_exact(cls, data) if cls else None
                    if m is None:
                        skipped[ch] = skipped.get(ch, 0) + 1
                        continue
                    name = type(m).__name__
                    log_ns = utime * 1000
                    pub_ns = m.utime * 1000 if hasattr(m, 'utime') and m.utime > 0 else log_ns
                    seq = number & 0xffffffff
                    fields = to_json_value(m)
                    if name == 'rgbd_frame_t' and images:
                        for suffix, sname, im in image_messages(m):
                            add(f'{ch}/{suffix}', sname, FOXGLOVE[sname], im, log_ns, pub_ns, seq)
                    if name == 'rgbd_frame_t':
                        fields['color'] = fields['depth'] = ''  # the images went to their topics
                    add(ch, name, schemas[name], fields, log_ns, pub_ns, seq)
                    if name == 'slam_pose_t':
                        p = pose_message(m)
                        if p is not None:
                            add(f'{ch}/pose', 'foxglove.PoseInFrame',
                                FOXGLOVE['foxglove.PoseInFrame'], p, log_ns, pub_ns, seq)
                w.finish()
            os.replace(part, out)
        except BaseException:
            if os.path.exists(part):
                os.remove(part)
            raise
    return counts, skipped, truncated_at, self_tests


def main():
    ap = argparse.ArgumentParser(prog='lcm_to_mcap.py', description=__doc__.split('\n\n')[0])
    ap.add_argument('log', help='LCM log file (lcm-logger)')
    ap.add_argument('out', help='MCAP file to write')
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument('--lcmtypes', default=os.path.join(root, 'lcmtypes'),
                    help='folder of the .lcm type definitions (default: the project\'s)')
    ap.add_argument('--lcm-gen', default='lcm-gen', help='the lcm-gen program')
    ap.add_argument('--no-images', action='store_true',
                    help='no image topics (RGBD_FRAME as JSON without its pixels)')
    a = ap.parse_args()
    try:
        import mcap  # noqa: F401
    except ImportError:
        print('lcm_to_mcap: error: the Python package mcap is missing: run with '
              'build/venv/bin/python3 (scripts/setup_deps.sh makes it)', file=sys.stderr)
        return 1
    if not os.path.isfile(a.log):
        print(f'lcm_to_mcap: error: {a.log}: no such file', file=sys.stderr)
        return 1
    try:
        counts, skipped, truncated_at, self_tests = convert(a.log, a.out, a.lcmtypes, a.lcm_gen,
                                                not a.no_images)
    except ConvertError as e:
        print(f'lcm_to_mcap: error: {e}', file=sys.stderr)
        return 1
    except OSError as e:
        print(f'lcm_to_mcap: error: {e}', file=sys.stderr)
        return 1
    for topic in sorted(counts):
        print(f'topic {topic} {counts[topic]}')
    for ch in sorted(skipped):
        print(f'skipped {ch} {skipped[ch]} (no type matches, or it does not decode)')
    if self_tests:
        print(f'lcm_self_test {self_tests} (the LCM library\'s start-up check; not converted)')
    if truncated_at is not None:
        print(f'lcm_to_mcap: warning: {a.log} ends inside the event at byte {truncated_at} '
              '(recording cut short); converted the events before it', file=sys.stderr)
    print(f'wrote {a.out}: {sum(counts.values())} messages on {len(counts)} topics')
    return 0


if __name__ == '__main__':
    sys.exit(main())
