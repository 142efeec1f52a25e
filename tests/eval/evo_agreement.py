#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""Checks that motionslam's `evaluate` gives evo's numbers on the same input.

For every trajectory pair in ../shared/data/trajectories and a grid of options (association
window, SE3 / Sim3 / no alignment, RPE step in frames with and without all pairs), runs evo's
Python API and `evaluate --json`, and compares ATE and RPE statistics (rmse, mean, median, std,
min, max): |ours - evo| <= 1e-6 (metres for translations, degrees for rotations). Writes the
largest differences to --out as JSON and prints a table. Exit 77 (ctest: skipped) when evo or
the data is missing, 1 on disagreement.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

TOL = 1e-6
STATS = ("rmse", "mean", "median", "std", "min", "max")


def skip(why):
    """Exit code 77 (ctest: skipped), or 1 in CI (CI=true): a CI run never skips a test."""
    if os.environ.get("CI") in ("true", "1"):
        print(f"FAIL: CI=true and this test cannot run: {why}")
        return 1
    print(f"SKIP: {why}")
    return 77


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--evaluate", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", default="")
    args = ap.parse_args()
    try:
        from evo.core import metrics, sync
        from evo.tools import file_interface
        import evo
    except ImportError as e:
        return skip(f"evo is not importable ({e}); scripts/setup_deps.sh makes the venv")
    pairs = [("freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt"),
             ("fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt")]
    if not all(os.path.isfile(os.path.join(args.data, f)) for p in pairs for f in p):
        return skip(f"trajectories not found in {args.data}")

    import logging
    logging.getLogger("evo").setLevel(logging.ERROR)
    worst = {"ate": 0.0, "ate_rot": 0.0, "rpe_trans": 0.0, "rpe_rot": 0.0}
    failures = []
    cases = 0
    for gt_name, est_name in pairs:
        gt_path = os.path.join(args.data, gt_name)
        est_path = os.path.join(args.data, est_name)
        ref_full = file_interface.read_tum_trajectory_file(gt_path)
        est_full = file_interface.read_tum_trajectory_file(est_path)
        for max_diff in (0.01, 0.02):
            for align in ("se3", "sim3", "none"):
                ref, est = sync.associate_trajectories(ref_full, est_full, max_diff=max_diff)
                if align != "none":
                    est.align(ref, correct_scale=(align == "sim3"))
                ape_t = metrics.APE(metrics.PoseRelation.translation_part)
                ape_t.process_data((ref, est))
                ape_r = metrics.APE(metrics.PoseRelation.rotation_angle_deg)
                ape_r.process_data((ref, est))
                for delta, all_pairs in ((1, False), (10, False), (30, False), (10, True)):
                    rpe_t = metrics.RPE(metrics.PoseRelation.translation_part, delta,
                                        metrics.Unit.frames, all_pairs=all_pairs)
                    rpe_t.process_data((ref, est))
                    rpe_r = metrics.RPE(metrics.PoseRelation.rotation_angle_deg, delta,
                                        metrics.Unit.frames, all_pairs=all_pairs)
                    rpe_r.process_data((ref, est))
                    with tempfile.NamedTemporaryFile(suffix=".json") as tmp:
                        cmd = [args.evaluate, "--gt", gt_path, "--est", est_path,
                               "--max-diff", str(max_diff), "--align", align,
                               "--delta", str(delta), "--delta-unit", "frames",
                               "--json", tmp.name]
                        if all_pairs:
                            cmd.append("--all-pairs")
                        r = subprocess.run(cmd, capture_output=True, text=True)
                        if r.returncode != 0:
                            print(r.stdout, r.stderr)
                            failures.append(" ".join(cmd))
                            continue
                        ours = json.load(open(tmp.name))
                    cases += 1
                    checks = (("ate", ours["ate"], ape_t.get_all_statistics()),
                              ("ate_rot", ours["ate_rot"], ape_r.get_all_statistics()),
                              ("rpe_trans", ours["rpe"]["trans"], rpe_t.get_all_statistics()),
                              ("rpe_rot", ours["rpe"]["rot"], rpe_r.get_all_statistics()))
                    if ours["association"]["matched"] != len(ref.timestamps):
                        failures.append(f"{est_name} {max_diff} matched {ours['association']['matched']} "
                                        f"vs evo {len(ref.timestamps)}")
                    for name, mine, theirs in checks:
                        for s in STATS:
                            d = abs(mine[s] - theirs[s])
                            worst[name] = max(worst[name], d)
                            if d > TOL:
                                failures.append(f"{est_name} max_diff={max_diff} align={align} "
                                                f"delta={delta} all_pairs={all_pairs} {name}.{s}: "
                                                f"ours {mine[s]!r} evo {theirs[s]!r}")
    print(f"evo {evo.__version__}: {cases} option combinations on {len(pairs)} trajectory pairs")
    print("largest |ours - evo|: " + ", ".join(f"{k} {v:.3g}" for k, v in worst.items()))
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"evo_version": evo.__version__, "cases": cases, "tolerance": TOL,
                       "max_abs_diff": worst, "failures": failures}, f, indent=2)
    if failures:
        print("DISAGREEMENT:\n  " + "\n  ".join(failures[:20]))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
