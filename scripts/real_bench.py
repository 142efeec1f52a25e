#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""Threaded and deterministic rgbd_slam on the real 7-Scenes segments, against ORB-SLAM2.

For every segment: R paced threaded runs (--realtime 1: frames arrive at their timestamps, as
from a camera), R flat-out threaded runs (every frame, as fast as tracking takes them) and one
deterministic run, all with --bench (OpenCV's ORB timed on the same frames in the same run, so
that speed is a ratio). Runs of one segment are interleaved (paced, flat, paced, ...) so that a
change in the machine's load shares out. Writes DIR/real_bench.json (every run and the summary)
and DIR/real_bench.md (the README table), and prints the table.

usage: real_bench.py --bin build/bin/rgbd_slam --settings config/sevenscenes.yaml --out DIR
                     [--runs 5] SEGMENT_DIR:PEER_ATE ...
"""
import argparse
import json
import os
import statistics
import subprocess
import sys


def run(args, seq, mode, out):
    cmd = [args.bin, "--settings", args.settings, "--sequence", seq, "--out", out, "--quiet", "--bench"]
    if mode == "paced":
        cmd += ["--realtime", "1"]
    elif mode == "deterministic":
        cmd += ["--deterministic"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"real_bench: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout[-2000:]}")
    with open(os.path.join(out, "timings.json")) as f:
        t = json.load(f)
    with open(os.path.join(out, "ate.json")) as f:
        a = json.load(f)
    st = t["stages"]
    ref = st["reference_orb"]
    return {
        "mode": mode,
        "ate_m": a["ate"]["rmse"],
        "frames": t["frames"],
        "tracked": t["tracked"],
        "dropped": t["dropped"],
        "keyframes": t["keyframes_inserted"],
        "tracking_median_ms": st["tracking"]["median"],
        "tracking_p95_ms": st["tracking"]["p95"],
        "reference_orb_median_ms": ref["median"],
        "tracking_median_over_orb": st["tracking"]["median"] / ref["median"],
        "tracking_p95_over_orb": st["tracking"]["p95"] / ref["median"],
        "map_wait_median_ms": st["map_wait"]["median"],
        "map_wait_p95_ms": st["map_wait"]["p95"],
        "map_wait_max_ms": st["map_wait"]["max"],
        "mapping_per_keyframe_ms": st["mapping"]["median"] if "mapping" in st else 0.0,
        "peak_rss_mb": t["peak_rss_mb"],
        "wall_s": t["wall_s"],
    }


def summary(runs):
    keys = [k for k in runs[0] if k != "mode"]
    s = {}
    for k in keys:
        v = [r[k] for r in runs]
        s[k] = {"median": statistics.median(v), "min": min(v), "max": max(v)}
    m = s["ate_m"]["median"]
    s["ate_spread_over_median"] = (s["ate_m"]["max"] - s["ate_m"]["min"]) / m if m > 0 else 0.0
    return s


def fmt(s, k, digits):
    v = s[k]
    if len(set([v["min"], v["max"]])) == 1:
        return f"{v['median']:.{digits}f}"
    return f"{v['median']:.{digits}f} [{v['min']:.{digits}f}–{v['max']:.{digits}f}]"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--settings", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("segments", nargs="+", help="SEGMENT_DIR:ORB-SLAM2 median ATE (m)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    result = {"runs_per_mode": args.runs, "segments": []}
    rows = []
    for spec in args.segments:
        seq, peer = spec.rsplit(":", 1)
        peer = float(peer)
        name = os.path.basename(os.path.normpath(seq))
        runs = {"paced": [], "flat": [], "deterministic": []}
        order = [m for _ in range(args.runs) for m in ("paced", "flat")] + ["deterministic"]
        for i, mode in enumerate(order):
            out = os.path.join(args.out, name, f"{i:02d}_{mode}")
            r = run(args, seq, mode, out)
            runs[mode].append(r)
            print(f"{name} {mode}: ATE {r['ate_m']:.4f} m, {r['keyframes']} keyframes, "
                  f"tracking {r['tracking_median_over_orb']:.2f} x ORB", flush=True)
        seg = {"segment": name, "sequence": seq, "orbslam2_median_ate_m": peer, "runs": runs,
               "summary": {m: summary(v) for m, v in runs.items()}}
        th = statistics.median([r["ate_m"] for r in runs["paced"] + runs["flat"]])
        det = runs["deterministic"][0]["ate_m"]
        seg["deterministic_over_threaded_median"] = det / th
        for mode in ("paced", "flat", "deterministic"):
            seg["summary"][mode]["ate_over_orbslam2"] = seg["summary"][mode]["ate_m"]["median"] / peer
        result["segments"].append(seg)
        for mode in ("paced", "flat", "deterministic"):
            s = seg["summary"][mode]
            n = len(runs[mode])
            rows.append(
                f"| {name} | {mode} ({n}) | {fmt(s, 'ate_m', 4)} | {s['ate_over_orbslam2']:.2f} | "
                f"{s['ate_spread_over_median'] * 100:.0f} % | {fmt(s, 'tracked', 0)} | "
                f"{fmt(s, 'dropped', 0)} | {fmt(s, 'keyframes', 0)} | "
                f"{s['tracking_median_over_orb']['median']:.2f} / {s['tracking_p95_over_orb']['median']:.2f} | "
                f"{s['map_wait_p95_ms']['median']:.3f} / {s['map_wait_max_ms']['max']:.1f} | "
                f"{s['mapping_per_keyframe_ms']['median']:.0f} | {s['peak_rss_mb']['median']:.0f} |")
    head = ("| segment | mode (runs) | ATE RMSE (m), median [min–max] | / ORB-SLAM2 | spread | "
            "frames tracked | dropped | keyframes | tracking median / p95 over ORB | "
            "map wait p95 / max (ms) | mapping per keyframe (ms) | peak RSS (MB) |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|")
    table = head + "\n" + "\n".join(rows) + "\n"
    for seg in result["segments"]:
        table += (f"\n{seg['segment']}: ORB-SLAM2 {seg['orbslam2_median_ate_m']:.4f} m (median of 5, "
                  f"../shared/data/peers); deterministic / threaded median "
                  f"{seg['deterministic_over_threaded_median']:.2f}")
    with open(os.path.join(args.out, "real_bench.json"), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(args.out, "real_bench.md"), "w") as f:
        f.write(table + "\n")
    print(table)


if __name__ == "__main__":
    main()
