#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""Figures of scripts/loop_bench.sh from rgbd_slam outputs and the sequences' ground truth.

  loop_bench.py closing SEQ ON_DIR OFF_DIR     ATE with / without loop closing, loop frame, revisit
  loop_bench.py false SEQ RUN_DIR              every closed loop checked against ground truth
  loop_bench.py gap SEQ RUN_DIR BEGIN END      first tracked frame after a blacked-out gap
  loop_bench.py same RUN_A RUN_B               largest pose difference between two runs (m, deg)
  loop_bench.py retrieval SEQ CSV DB_RANGE     place_eval's rankings against ground-truth overlap

A view overlap is the fraction of one frame's depth pixels (a 16-px grid) that, moved by the
ground-truth poses, project inside the other frame in front of it. A loop is true when the two
frames' overlap is at least 0.2; the revisit is the first frame of the second half of the
sequence whose overlap with one of the first 30 frames reaches 0.5.
"""
import json
import math
import sys

import numpy as np
from PIL import Image


def read_tum(path):
    out = {}
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        out[v[0]] = np.array(v[1:8])
    return out


def T_of(v):
    x, y, z, w = v[3:7]
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = v[:3]
    return T


class Sequence:
    def __init__(self, d):
        self.d = d
        self.frames = []  # (stamp, depth path)
        for line in open(d + '/associations.txt'):
            if line.startswith('#') or not line.strip():
                continue
            p = line.split()
            self.frames.append((float(p[0]), p[3]))
        gt = read_tum(d + '/groundtruth.txt')
        keys = sorted(gt)
        self.gt = []
        for s, _ in self.frames:
            k = min(keys, key=lambda t: abs(t - s)) if len(keys) < 50 else keys[
                int(np.clip(np.searchsorted(keys, s), 0, len(keys) - 1))]
            self.gt.append(T_of(gt[k]))
        self.K, self.w, self.h, self.factor = self._camera()

    def _camera(self):
        vals = {}
        for line in open(self.d + '/settings.yaml'):
            if ':' in line and not line.startswith('%'):
                k, v = line.split(':', 1)
                try:
                    vals[k.strip()] = float(v.split('#')[0])
                except ValueError:
                    pass
        K = np.array([[vals['Camera.fx'], 0, vals['Camera.cx']], [0, vals['Camera.fy'], vals['Camera.cy']],
                      [0, 0, 1]])
        return K, vals.get('Camera.width', 640), vals.get('Camera.height', 480), vals.get(
            'DepthMapFactor', 5000)

    def points(self, i, step=16):
        z = np.asarray(Image.open(self.d + '/' + self.frames[i][1]), dtype=np.float64) / self.factor
        v, u = np.mgrid[0:z.shape[0]:step, 0:z.shape[1]:step]
        z = z[v, u]
        ok = z > 0
        u, v, z = u[ok], v[ok], z[ok]
        x = (u - self.K[0, 2]) / self.K[0, 0] * z
        y = (v - self.K[1, 2]) / self.K[1, 1] * z
        return np.stack([x, y, z, np.ones_like(z)])

    def overlap(self, i, j, pts=None):
        """Fraction of frame i's depth points seen by frame j (ground truth)."""
        P = self.points(i) if pts is None else pts
        if P.shape[1] == 0:
            return 0.0
        Q = np.linalg.inv(self.gt[j]) @ self.gt[i] @ P
        z = Q[2]
        front = z > 0.05
        u = self.K[0, 0] * Q[0] / np.where(front, z, 1) + self.K[0, 2]
        v = self.K[1, 1] * Q[1] / np.where(front, z, 1) + self.K[1, 2]
        inside = front & (u >= 0) & (u < self.w) & (v >= 0) & (v < self.h)
        return float(inside.mean())


def index_of(seq, frame_stamp_or_id):
    return int(frame_stamp_or_id)


def closing(seq_dir, on, off):
    seq = Sequence(seq_dir)
    a_on = json.load(open(on + '/ate.json'))['ate']['rmse']
    a_off = json.load(open(off + '/ate.json'))['ate']['rmse']
    loops = json.load(open(on + '/loops.json'))['loops']
    n = len(seq.frames)
    early = [seq.points(i) for i in range(0, min(30, n), 5)]
    revisit = None
    for f in range(n // 2, n):
        if max(seq.overlap(e, f, P) for e, P in zip(range(0, 30, 5), early)) >= 0.5:
            revisit = f
            break
    first = loops[0]['frame'] if loops else None
    print(f"ATE RMSE with loop closing {a_on:.4f} m, without {a_off:.4f} m, ratio {a_on / a_off:.3f} "
          f"(target <= 0.5)")
    print(f"loops closed {len(loops)}; first at frame {first}" +
          (f" with frame {loops[0]['loop_frame']} (overlap "
           f"{seq.overlap(loops[0]['frame'], loops[0]['loop_frame']):.2f})" if loops else ""))
    print(f"revisit (overlap >= 0.5 with one of frames 0..29): frame {revisit}; "
          f"closed {first - revisit if first is not None and revisit is not None else 'n/a'} frames "
          f"after it (target <= 30)")
    ok = loops and revisit is not None and a_on <= 0.5 * a_off and first - revisit <= 30
    return 0 if ok else 1


def pair_error(seq, run, a, b):
    """Error of the final trajectory's relative pose between frames a and b against the ground
    truth (m, deg); None when one of them has no pose."""
    est = read_tum(run + '/CameraTrajectory.txt')
    keys = sorted(est)
    stamps = [s for s, _ in seq.frames]
    def pose(i):
        k = min(keys, key=lambda t: abs(t - stamps[i]))
        return T_of(est[k]) if abs(k - stamps[i]) < 1e-4 else None
    Ea, Eb = pose(a), pose(b)
    if Ea is None or Eb is None:
        return None
    D = np.linalg.inv(np.linalg.inv(seq.gt[a]) @ seq.gt[b]) @ (np.linalg.inv(Ea) @ Eb)
    ang = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(D[:3, :3]) - 1) / 2))))
    return float(np.linalg.norm(D[:3, 3])), ang


def false_loops(seq_dir, run):
    seq = Sequence(seq_dir)
    loops = json.load(open(run + '/loops.json'))['loops']
    bad = 0
    for l in loops:
        o = max(seq.overlap(l['frame'], l['loop_frame']), seq.overlap(l['loop_frame'], l['frame']))
        true = o >= 0.2
        bad += not true
        e = pair_error(seq, run, l['frame'], l['loop_frame'])
        err = f"; the two frames' relative pose in the final trajectory is off by {e[0]:.3f} m, " \
              f"{e[1]:.2f} deg" if e else ""
        print(f"  loop frame {l['frame']} with {l['loop_frame']}: ground-truth overlap {o:.2f} -> "
              f"{'true' if true else 'FALSE'} (moved {l['correction_m']:.3f} m){err}")
    print(f"{seq_dir.rstrip('/').split('/')[-1]}: loops closed {len(loops)}, false {bad}")
    return 1 if bad else 0


def gap(seq_dir, run, begin, end):
    seq = Sequence(seq_dir)
    est = read_tum(run + '/CameraTrajectory.txt')
    stamps = [s for s, _ in seq.frames]
    tracked = [i for i, s in enumerate(stamps) if any(abs(s - t) < 1e-4 for t in est)]
    after = [i for i in tracked if i >= end]
    in_gap = [i for i in tracked if begin <= i < end]
    first = after[0] if after else None
    print(f"blacked-out frames {begin}..{end - 1}: tracked in the gap {len(in_gap)}; first tracked "
          f"frame after it {first} ({first - end if first is not None else 'n/a'} frames after the first "
          f"usable frame, target <= 10)")
    return 0 if first is not None and first - end <= 10 else 1


def same(a, b):
    A = read_tum(a + '/CameraTrajectory.txt')
    B = read_tum(b + '/CameraTrajectory.txt')
    common = sorted(set(A) & set(B))
    worst_t, worst_r = 0.0, 0.0
    for s in common:
        Ta, Tb = T_of(A[s]), T_of(B[s])
        worst_t = max(worst_t, float(np.linalg.norm(Ta[:3, 3] - Tb[:3, 3])))
        R = Ta[:3, :3].T @ Tb[:3, :3]
        worst_r = max(worst_r, math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))))
    print(f"poses compared {len(common)} (first run {len(A)}, second run {len(B)}); largest "
          f"difference {worst_t * 100:.3f} cm, {worst_r:.3f} deg (target < 1 cm)")
    return 0 if common and len(common) == len(A) and worst_t < 0.01 else 1


def retrieval(seq_dir, csv, db_range):
    """Per index of place_eval's CSV: a query is positive when some database frame sees at least
    half of its depth points (overlap >= 0.5); its true revisit is the database frame with the
    largest overlap. Precision at 1: the best-scored frame has overlap >= 0.5; recall at 5: one
    of the five best does; the true revisit's rank (a frame beyond the CSV's top-N, or not
    scored at all, counts as rank N + 1)."""
    seq = Sequence(seq_dir)
    first, last, step = (int(x) for x in db_range.split(':'))
    db = list(range(first, last + 1, step))
    rows = {}
    top_n = 0
    for line in open(csv):
        if line.startswith('index'):
            continue
        kind, q, r, f, sc = line.strip().split(',')
        rows.setdefault(kind, {}).setdefault(int(q), []).append((int(r), int(f), float(sc)))
        top_n = max(top_n, int(r))
    queries = sorted({q for k in rows.values() for q in k})
    over = {}
    for q in queries:
        P = seq.points(q)
        over[q] = {f: seq.overlap(q, f, P) for f in db}
    pos = [q for q in queries if max(over[q].values()) >= 0.5]
    print(f"{seq_dir.rstrip('/').split('/')[-1]}: database frames {first}..{last} step {step} "
          f"({len(db)}), queries {len(queries)}, positive {len(pos)} (a database frame sees >= 0.5 "
          f"of the query)")
    for kind in sorted(rows):
        p1 = r5 = 0
        ranks = []
        for q in pos:
            ranked = [f for _, f, _ in sorted(rows[kind].get(q, []))]
            truth = max(over[q], key=lambda f: over[q][f])
            p1 += bool(ranked) and over[q][ranked[0]] >= 0.5
            r5 += any(over[q][f] >= 0.5 for f in ranked[:5])
            ranks.append(ranked.index(truth) + 1 if truth in ranked else top_n + 1)
        n = max(1, len(pos))
        # Separation: how often a positive query's best score beats a negative one's (no
        # database frame sees >= 0.2 of it), 1 = a threshold separates them.
        def best(q):
            r = rows[kind].get(q, [])
            return max((sc for _, _, sc in r), default=0.0)
        neg = [q for q in queries if max(over[q].values()) < 0.2]
        pairs = [(best(a), best(b)) for a in pos for b in neg]
        auc = (sum(1.0 if a > b else 0.5 if a == b else 0.0 for a, b in pairs) / len(pairs)
               if pairs else float('nan'))
        print(f"  {kind}: precision at 1 {p1 / n:.3f}, recall at 5 {r5 / n:.3f}, rank of the true "
              f"revisit: median {float(np.median(ranks)) if ranks else float('nan'):.1f}, mean "
              f"{float(np.mean(ranks)) if ranks else float('nan'):.2f} (>{top_n} counted as "
              f"{top_n + 1}), first {sum(r == 1 for r in ranks)} of {len(ranks)}; best-score "
              f"separation of {len(pos)} positive from {len(neg)} negative queries {auc:.3f}")
    return 0


if __name__ == '__main__':
    cmd = sys.argv[1]
    if cmd == 'closing':
        sys.exit(closing(*sys.argv[2:5]))
    if cmd == 'false':
        sys.exit(false_loops(*sys.argv[2:4]))
    if cmd == 'gap':
        sys.exit(gap(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])))
    if cmd == 'same':
        sys.exit(same(sys.argv[2], sys.argv[3]))
    if cmd == 'retrieval':
        sys.exit(retrieval(sys.argv[2], sys.argv[3], sys.argv[4]))
    sys.exit(__doc__)
