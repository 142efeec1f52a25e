#!/usr/bin/env python3
"""Tables (Markdown) and a bar chart (PNG) from scripts/ablation.sh's runs/<scenario>/<filter>/<run>/metrics.json."""
import argparse
import json
import math
import os

ap = argparse.ArgumentParser()
ap.add_argument("--runs-dir", required=True)
ap.add_argument("--out", required=True)
ap.add_argument("--mode", default="threaded")
ap.add_argument("--runs", type=int, default=1)
ap.add_argument("--scenarios", nargs="+", required=True)
ap.add_argument("--filters", nargs="+", required=True)
a = ap.parse_args()


def load(sc, f):
    d = os.path.join(a.runs_dir, sc, f)
    out = []
    if not os.path.isdir(d):
        return out
    for r in sorted(os.listdir(d)):
        p = os.path.join(d, r, "metrics.json")
        if os.path.isfile(p):
            with open(p) as fh:
                out.append(json.load(fh))
    return out


cells = {(sc, f): load(sc, f) for sc in a.scenarios for f in a.filters}


def stat(ms, key):
    v = [m[key] for m in ms if key in m and not m.get("failed")]
    if not v:
        return None, None
    return min(v), sum(v) / len(v)


def fmt(x, nd=4):
    return "—" if x is None else f"{x:.{nd}f}"


lines = [f"# Keypoint-filter ablation ({a.mode} mode, {a.runs} run(s) per cell)", ""]
if a.mode == "deterministic":
    lines += ["System.Deterministic = 1: each cell ran once (the same input gives the same bytes, so "
              "best = mean).", ""]
else:
    lines += [f"Threaded local mapping: {a.runs} runs per cell; best = lowest, mean = average "
              "over the runs that tracked.", ""]
for key, title, nd in [("ate_rmse_m", "ATE RMSE (m)", 4), ("rpe_trans_rmse_m", "RPE translational RMSE (m per s)", 4),
                       ("rpe_rot_rmse_deg", "RPE rotational RMSE (deg per s)", 3)]:
    lines += [f"## {title}", ""]
    hdr = "| sequence | " + " | ".join(a.filters) + " |"
    lines += [hdr, "|---|" + "---:|" * len(a.filters)]
    for sc in a.scenarios:
        row = [sc]
        for f in a.filters:
            best, mean = stat(cells[(sc, f)], key)
            row.append(fmt(best, nd) if a.runs == 1 else f"{fmt(best, nd)} / {fmt(mean, nd)}")
        lines.append("| " + " | ".join(row) + " |")
    if a.runs > 1:
        lines += ["", "(best / mean)"]
    lines.append("")
lines += ["## Dynamic keypoints: precision / recall against the ground-truth masks", "",
          "A keypoint on a moving object's pixel is truly dynamic; one off the objects but within 2 px "
          "(L1) of one is left out (its patch straddles the silhouette). Summed over all frames "
          "(first run).", ""]
lines += ["| sequence | " + " | ".join(a.filters) + " |", "|---|" + "---:|" * len(a.filters)]
for sc in a.scenarios:
    row = [sc]
    for f in a.filters:
        ms = [m for m in cells[(sc, f)] if "keypoints" in m]
        if not ms:
            row.append("—")
            continue
        k = ms[0]["keypoints"]
        row.append(f"{k['precision']:.3f} / {k['recall']:.3f}")
    lines.append("| " + " | ".join(row) + " |")
lines += ["", "## Cost per frame (median filter time / median ORB extraction time, same run; "
          "median over the runs)", ""]
lines += ["| sequence | " + " | ".join(a.filters) + " |", "|---|" + "---:|" * len(a.filters)]
for sc in a.scenarios:
    row = [sc]
    for f in a.filters:
        v = sorted(m["filter_over_orb"] for m in cells[(sc, f)] if "filter_over_orb" in m)
        row.append(f"{v[len(v) // 2]:.3f}" if v else "—")
    lines.append("| " + " | ".join(row) + " |")
# The checks on mean ATE: the best filter (oracle and none aside) against the oracle, and
# the unfiltered tracker against the best filter.
if "oracle" in a.filters and "none" in a.filters:
    lines += ["", "## Best filter against the oracle and the unfiltered tracker (mean ATE)", "",
              "| sequence | best filter | its ATE (m) | oracle (m) | best / oracle | none (m) | none / best |",
              "|---|---|---:|---:|---:|---:|---:|"]
    for sc in a.scenarios:
        cand = []
        for f in a.filters:
            if f in ("oracle", "none"):
                continue
            _, mean = stat(cells[(sc, f)], "ate_rmse_m")
            if mean is not None:
                cand.append((mean, f))
        _, orc = stat(cells[(sc, "oracle")], "ate_rmse_m")
        _, non = stat(cells[(sc, "none")], "ate_rmse_m")
        if not cand or orc is None or non is None:
            continue
        best, bf = min(cand)
        lines.append(f"| {sc} | {bf} | {best:.4f} | {orc:.4f} | {best / orc:.2f} | {non:.4f} | "
                     f"{non / best:.0f} |")
lines += ["", "## Frames tracked (first run)", ""]
lines += ["| sequence | " + " | ".join(a.filters) + " |", "|---|" + "---:|" * len(a.filters)]
for sc in a.scenarios:
    row = [sc]
    for f in a.filters:
        ms = cells[(sc, f)]
        row.append(f"{ms[0]['tracked']}/{ms[0]['frames']}" if ms and "tracked" in ms[0] else "—")
    lines.append("| " + " | ".join(row) + " |")
with open(os.path.join(a.out, "ablation.md"), "w") as fh:
    fh.write("\n".join(lines) + "\n")

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(12, 4.5))
w = 0.8 / len(a.filters)
for j, f in enumerate(a.filters):
    ys = []
    for sc in a.scenarios:
        best, _ = stat(cells[(sc, f)], "ate_rmse_m")
        ys.append(best if best is not None else float("nan"))
    ax.bar([i + j * w for i in range(len(a.scenarios))], ys, w, label=f)
ax.set_yscale("log")
ax.set_xticks([i + 0.4 - w / 2 for i in range(len(a.scenarios))])
ax.set_xticklabels(a.scenarios)
ax.set_ylabel("ATE RMSE (m, best run, log scale)")
ax.set_title(f"Keypoint filters on synthetic dynamic sequences ({a.mode}, {a.runs} run(s) per cell)")
ax.legend(ncol=5, fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(a.out, "ablation_ate.png"), dpi=110)
