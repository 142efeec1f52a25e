#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""Scores rgbd_slam's mobile_objects.csv against a synthetic sequence's ground truth.

  mobile_eval.py trial SEQ_DIR OUT_DIR            -> prints one JSON line (metrics of one trial)
  mobile_eval.py objects SEQ_DIR OUT_DIR          -> one JSON line: every true mover (instance masks)
                                                     vs the reports; false objects, id switches
  mobile_eval.py tables RESULTS.jsonl OUT_DIR      -> table1.md, table2.md, PNG plots, summary.json

Frames: rgbd_slam's world frame is the first camera frame; ground truth (gt/objects.txt, world of
the simulator) is mapped into it with the first ground-truth camera pose. An object report
matches the true object when its position is within MATCH_RADIUS of the true box centre (its
points lie on the visible faces, up to half the box depth from the centre); any other report is
a false positive.
"""
import json
import math
import os
import sys

import numpy as np

MATCH_RADIUS = 0.35  # m


def quat_to_R(qx, qy, qz, qw):
    x, y, z, w = qx, qy, qz, qw
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def read_rows(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                rows.append(line.split())
    return rows


def box_size(seq):
    import re
    txt = open(os.path.join(seq, "scenario.yaml")).read()
    m = re.search(r"size:\s*\[\s*([-\d.eE+]+)\s*,\s*([-\d.eE+]+)\s*,\s*([-\d.eE+]+)\s*\]",
                  txt[txt.find("objects"):])
    return [float(m.group(i)) for i in (1, 2, 3)] if m else [0.3, 0.2, 0.35]


def trial(seq, out):
    gt = read_rows(os.path.join(seq, "groundtruth.txt"))
    t0, *p = [float(v) for v in gt[0]]
    R_w_c0 = quat_to_R(*p[3:7])
    c0 = np.array(p[0:3])
    R_c0_w = R_w_c0.T
    size = box_size(seq)
    objs = {}
    for r in read_rows(os.path.join(seq, "gt", "objects.txt")):
        t = round(float(r[0]), 6)
        pos = np.array([float(v) for v in r[2:5]])
        R = quat_to_R(*[float(v) for v in r[5:9]])
        centre = pos + R @ np.array([0, 0, size[2] / 2])  # pose at the bottom face's centre
        vel = np.array([float(v) for v in r[9:12]])
        objs[t] = (R_c0_w @ (centre - c0), R_c0_w @ vel)
    visible = {}
    for r in read_rows(os.path.join(seq, "gt", "boxes.txt")):
        if int(r[6]) >= 500:
            visible[round(float(r[0]), 6)] = True
    first_visible = min(visible) if visible else None
    reports = []
    with open(os.path.join(out, "mobile_objects.csv")) as f:
        header = f.readline().strip().split(",")
        assert header[:13] == "timestamp,id,x,y,z,vx,vy,vz,n_points,u0,v0,u1,v1".split(","), header
        state = header.index("state") if "state" in header else None
        for line in f:
            v = line.strip().split(",")
            if len(v) == len(header) and (state is None or v[state] == "reported"):
                reports.append((round(float(v[0]), 6), int(v[1]), np.array([float(x) for x in v[2:5]]),
                                np.array([float(x) for x in v[5:8]]), int(v[8])))
    true_ids, fp_ids = {}, {}
    vel_err, pos_err, first_det = [], [], None
    for t, oid, pos, vel, n in reports:
        g = objs.get(t)
        if g is not None and np.linalg.norm(pos - g[0]) <= MATCH_RADIUS:
            true_ids[oid] = max(true_ids.get(oid, 0), n)
            sp = np.linalg.norm(g[1])
            if sp > 0:
                vel_err.append(float(np.linalg.norm(vel - g[1]) / sp))
            pos_err.append(float(np.linalg.norm(pos - g[0])))
            if first_det is None:
                first_det = t
        else:
            fp_ids[oid] = max(fp_ids.get(oid, 0), n)
    # An id that matched the true object at some time is the true object's track.
    for oid in list(fp_ids):
        if oid in true_ids:
            fp_ids.pop(oid)
    detected = bool(true_ids)
    top = detected and max(true_ids.values()) >= max(fp_ids.values(), default=0)
    ate = None
    ate_path = os.path.join(out, "ate.json")
    if os.path.exists(ate_path):
        try:
            ate = json.load(open(ate_path))["ate"]["rmse"]
        except (KeyError, ValueError):
            ate = None
    timings = json.load(open(os.path.join(out, "timings.json")))
    return {
        "detected": detected,
        "no_false_positive": detected and not fp_ids,
        "top": bool(top),
        "false_positive_ids": len(fp_ids),
        "median_velocity_error": float(np.median(vel_err)) if vel_err else None,
        "median_position_error_m": float(np.median(pos_err)) if pos_err else None,
        "time_to_detection_s": (first_det - first_visible) if (first_det is not None and
                                                               first_visible is not None) else None,
        "ate_m": ate,
        "mobile_over_orb_extraction": timings.get("mobile_over_orb_extraction"),
    }


def fmt(v, pct=False, digits=2):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{100 * v:.0f} %" if pct else f"{v:.{digits}f}"


def tables(results_path, out):
    rows = [json.loads(l) for l in open(results_path) if l.strip()]
    summary = {}
    md = []
    # Table I
    t1 = [r for r in rows if r["protocol"] == "table1"]
    if t1:
        report = {("rot_pos", 100): "1.00 / 0.50 / 0.80", ("rot_pos", 50): "0.90 / 0.90 / 0.90",
                  ("pos", 100): "0.60 / 0.50 / 0.60", ("pos", 50): "0.30 / 0.30 / 0.30"}
        md1 = _table1(t1, lambda r: (r["detected"], r["no_false_positive"], r["top"]),
                      "report (R / any / top)", lambda src, th: report[(src, th)], "table1", summary)
        open(os.path.join(out, "table1.md"), "w").write("\n".join(md1) + "\n")
        md += ["Table I (camera 2 cm/s, object 1 cm/s perpendicular):", ""] + md1 + [""]
    # Table II
    t2 = [r for r in rows if r["protocol"] == "table2"]
    if t2:
        speeds = sorted({r["speed_cms"] for r in t2})
        dists = sorted({r["distance_m"] for r in t2})
        report = {(1, 1.0): "100 %", (2, 1.0): "90 %", (5, 1.0): "10 %", (10, 1.0): "0 %",
                  (1, 3.0): "90 %", (2, 3.0): "90 %", (5, 3.0): "50 %", (10, 3.0): "20 %"}
        hdr = "| speed |" + "".join(f" {d:g} m: detected | vel. err. | pos. err. (m) | to detection (s) | report |" for d in dists)
        md2 = [hdr, "|---|" + "---|---|---|---|---|" * len(dists)]
        all_vel = []
        plot = {d: [] for d in dists}
        for s in speeds:
            line = f"| {s:g} cm/s |"
            for d in dists:
                c = [r for r in t2 if r["speed_cms"] == s and r["distance_m"] == d]
                if not c:
                    line += " – | – | – | – | – |"
                    continue
                det = sum(r["detected"] for r in c) / len(c)
                ve = [r["median_velocity_error"] for r in c if r["median_velocity_error"] is not None]
                pe = [r["median_position_error_m"] for r in c if r["median_position_error_m"] is not None]
                td = [r["time_to_detection_s"] for r in c if r["time_to_detection_s"] is not None]
                all_vel += ve
                mv = float(np.median(ve)) if ve else None
                mp = float(np.median(pe)) if pe else None
                mt = float(np.median(td)) if td else None
                line += (f" {det * 100:.0f} % ({len(c)}) | {fmt(mv, pct=True)} | {fmt(mp)} | {fmt(mt)} |"
                         f" {report.get((int(s), d), '–')} |")
                plot[d].append((s, det, mv, mt))
                summary[f"table2/{s:g}cms/{d:g}m"] = {"trials": len(c), "detection": det,
                                                      "median_velocity_error": mv,
                                                      "median_position_error_m": mp,
                                                      "median_time_to_detection_s": mt}
            md2.append(line)
        overall = float(np.median(all_vel)) if all_vel else None
        summary["table2/median_velocity_error_all"] = overall
        md2.append("")
        md2.append(f"Median relative velocity error over all detected trials: {fmt(overall, pct=True)}")
        open(os.path.join(out, "table2.md"), "w").write("\n".join(md2) + "\n")
        md += ["Table II (static camera, object crossing at 1 m and 3 m):", ""] + md2 + [""]
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(1, 3, figsize=(14, 4))
            for d in dists:
                pts = sorted(plot[d])
                xs = [p[0] for p in pts]
                ax[0].plot(xs, [100 * p[1] for p in pts], "o-", label=f"{d:g} m")
                ax[1].plot(xs, [100 * p[2] if p[2] is not None else np.nan for p in pts], "o-", label=f"{d:g} m")
                ax[2].plot(xs, [p[3] if p[3] is not None else np.nan for p in pts], "o-", label=f"{d:g} m")
            rep_x = [1, 2, 5, 10]
            ax[0].plot(rep_x, [100, 90, 10, 0], "k--", alpha=0.5, label="report, 1 m")
            ax[0].plot(rep_x, [90, 90, 50, 20], "k:", alpha=0.5, label="report, 3 m")
            for a, t in zip(ax, ["detection (%)", "median velocity error (%)", "time to detection (s)"]):
                a.set_xscale("log")
                a.set_xlabel("object speed (cm/s)")
                a.set_title(t)
                a.grid(True, alpha=0.3)
                a.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(out, "table2.png"), dpi=100)
        except ImportError:
            print("matplotlib missing: no plots (scripts/setup_deps.sh installs it)", file=sys.stderr)
    # Fig. 3 case and cost
    f3 = [r for r in rows if r["protocol"] == "fig3"]
    if f3:
        md3 = ["| box speed | camera drift from start (max, m) | ATE (m) | box detected |", "|---|---|---|---|"]
        for r in sorted(f3, key=lambda r: r["speed_cms"]):
            md3.append(f"| {r['speed_cms']:g} cm/s | {r['max_drift_m']:.4f} | {fmt(r['ate_m'], digits=4)} | {'yes' if r['detected'] else 'no'} |")
            summary[f"fig3/{r['speed_cms']:g}cms"] = {"max_drift_m": r["max_drift_m"], "detected": r["detected"]}
        open(os.path.join(out, "fig3.md"), "w").write("\n".join(md3) + "\n")
        md += ["Fig. 3 case (box ~30 % of a still camera's view):", ""] + md3 + [""]
    md += real_tables(rows, summary, out)
    json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
    open(os.path.join(out, "tables.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))


def _emit(out, name, title, table):
    """Writes a table (markdown lines) to OUT/name and returns it with its title for tables.md."""
    open(os.path.join(out, name), "w").write("\n".join(table) + "\n")
    return [title, ""] + table + [""]


def _table1(rows, scores, right_title, right, key, summary):
    """Table I's rows (sources x threshold): recall, precision (any), precision (top) from
    scores(row) -> (detected, no other object, top is the true object); `right(src, th)` fills the
    last column; figures go to summary[f"{key}/{src}/{th}"]."""
    t = ["| Outliers, threshold | trials | Recall | Precision (any) | Precision (top) | " + right_title + " |",
         "|---|---|---|---|---|---|"]
    for src in ("rot_pos", "pos"):
        for th in (100, 50):
            c = [scores(r) for r in rows if r["sources"] == src and r["threshold"] == th]
            if not c:
                continue
            n = len(c)
            rec, pa, pt = (sum(x[i] for x in c) / n for i in range(3))
            name = ("Rot. + Pos." if src == "rot_pos" else "Pos.") + (", High" if th == 100 else ", Low")
            t.append(f"| {name} ({th}) | {n} | {rec:.2f} | {pa:.2f} | {pt:.2f} | {right(src, th)} |")
            summary[f"{key}/{src}/{th}"] = {"trials": n, "recall": rec, "precision_any": pa, "precision_top": pt}
    return t


def _objects_cells(rows):
    """Per-sequence figures of objects_trial rows: detected movers, false objects, the most id
    switches of a mover, per-crossing switches, delay and velocity error (medians)."""
    det = sum(o["detected"] for r in rows for o in r["true_objects"].values())
    movers = sum(len(r["true_objects"]) for r in rows)
    sw = [o["id_switches"] for r in rows for o in r["true_objects"].values()]
    per_cross = [o["id_switches"] / max(1, o["segments"]) for r in rows for o in r["true_objects"].values()]
    delay = [o["delay_s"] for r in rows for o in r["true_objects"].values() if o["delay_s"] is not None]
    ve = [o["median_velocity_error"] for r in rows for o in r["true_objects"].values()
          if o["median_velocity_error"] is not None]
    return {"trials": len(rows), "detected": det, "movers": movers,
            "false_objects": sum(r["false_objects"] for r in rows),
            "max_id_switches": max(sw, default=0),
            "max_switches_per_crossing": max(per_cross, default=0.0),
            "median_delay_s": float(np.median(delay)) if delay else None,
            "median_velocity_error": float(np.median(ve)) if ve else None}


def real_tables(rows, summary, out):
    md = []
    rc = [r for r in rows if r["protocol"] == "real_cross"]
    if rc:
        speeds = sorted({r["speed_cms"] for r in rc})
        dists = sorted({r["distance_m"] for r in rc})
        hdr = "| speed |" + "".join(f" {d:g} m: detected | false objects | id switches (max) | to detection (s) | vel. err. |" for d in dists)
        t = [hdr, "|---|" + "---|---|---|---|---|" * len(dists)]
        for sp in speeds:
            line = f"| {sp:g} cm/s |"
            for d in dists:
                c = _objects_cells([r for r in rc if r["speed_cms"] == sp and r["distance_m"] == d])
                summary[f"real_cross/{sp:g}cms/{d:g}m"] = c
                line += (f" {c['detected']}/{c['movers']} | {c['false_objects']} | {c['max_id_switches']} |"
                         f" {fmt(c['median_delay_s'])} | {fmt(c['median_velocity_error'], pct=True)} |")
            t.append(line)
        md += _emit(out, "real_cross.md", "Real 7-Scenes background, still camera, box crossing (trials per cell: "
               f"{len(rc) // max(1, len(speeds) * len(dists))}):", t)
    r1 = [r for r in rows if r["protocol"] == "real_table1"]
    if r1:
        def scores(r):
            found = all(o["detected"] for o in r["true_objects"].values())
            return found, found and r["false_objects"] == 0, bool(r.get("top_is_true"))

        def synthetic(src, th):
            c = summary.get(f"table1/{src}/{th}")
            return "–" if not c else f"{c['recall']:.2f} / {c['precision_any']:.2f} / {c['precision_top']:.2f}"
        t = _table1(r1, scores, "synthetic (R / any / top)", synthetic, "real_table1", summary)
        md += _emit(out, "real_table1.md", "Table I on the real background (real hand-held camera, box 1.5 m ahead at 1 cm/s):", t)
    rf = [r for r in rows if r["protocol"] == "real_fig3"]
    if rf:
        t = ["| box speed | camera drift from start (max, m) | ATE (m) | box detected | false objects | id switches |",
             "|---|---|---|---|---|---|"]
        for r in sorted(rf, key=lambda r: r["speed_cms"]):
            c = _objects_cells([r])
            summary[f"real_fig3/{r['speed_cms']:g}cms"] = dict(c, max_drift_m=r.get("max_drift_m"), ate_m=r.get("ate_m"))
            t.append(f"| {r['speed_cms']:g} cm/s | {fmt(r.get('max_drift_m'), digits=4)} | {fmt(r.get('ate_m'), digits=4)} |"
                     f" {'yes' if c['detected'] else 'no'} | {c['false_objects']} | {c['max_id_switches']} |")
        md += _emit(out, "real_fig3.md", "Real 7-Scenes background, the Fig. 3 case (box ~30 % of a still camera's view at 1 m):", t)
    rs = [r for r in rows if r["protocol"] == "real_seq"]
    if rs:
        t = ["| sequence | filter | camera ATE (m) | movers detected | false objects | id switches per mover (max) | per crossing (max) | to detection (s) | vel. err. |",
             "|---|---|---|---|---|---|---|---|---|"]
        for r in sorted(rs, key=lambda r: (r["scenario"], r["filter"] != "none")):
            c = _objects_cells([r])
            summary[f"real_seq/{r['scenario']}/{r['filter']}"] = dict(c, ate_m=r.get("ate_m"))
            t.append(f"| {r['scenario']} | {r['filter']} | {fmt(r.get('ate_m'), digits=4)} | {c['detected']}/{c['movers']} |"
                     f" {c['false_objects']} | {c['max_id_switches']} | {c['max_switches_per_crossing']:.1f} |"
                     f" {fmt(c['median_delay_s'])} | {fmt(c['median_velocity_error'], pct=True)} |")
        md += _emit(out, "real_seq.md", "Real 7-Scenes background, people and a pushed box (300 frames each):", t)
    return md


def drift(out):
    """Largest distance of the estimated camera centre from its first position (m)."""
    rows = read_rows(os.path.join(out, "CameraTrajectory.txt"))
    p = np.array([[float(v) for v in r[1:4]] for r in rows])
    return float(np.max(np.linalg.norm(p - p[0], axis=1))) if len(p) else float("nan")


def _settings_value(seq, key, default):
    import re
    m = re.search(r"^" + re.escape(key) + r":\s*([-\d.eE+]+)", open(os.path.join(seq, "settings.yaml")).read(), re.M)
    return float(m.group(1)) if m else default


def objects_trial(seq, out, stride=4):
    """Every true mover of a sequence with instance masks (gt/masks, gt/objects.txt) against the
    reports of mobile_objects.csv. A report is near a true mover when its position is within
    MATCH_RADIUS of one of the mover's visible surface points in that frame (the masked pixels of
    the rendered depth, every `stride`-th pixel, in the first camera's frame). An id is a true
    track when it is near a mover in at least 10 of its reported frames, or in all of them if it
    was reported fewer times; otherwise it is a false object. Per true object: detected, the first
    detection's delay after it became visible (>= 500 px), id switches (changes of the id of the
    reports near it, in time order), visible segments (crossings), median velocity error."""
    from PIL import Image
    cam = {k: _settings_value(seq, "Camera." + k, d) for k, d in
           (("fx", 525.0), ("fy", 525.0), ("cx", 319.5), ("cy", 239.5))}
    factor = _settings_value(seq, "DepthMapFactor", 5000.0)
    gt = {round(float(r[0]), 6): [float(v) for v in r[1:8]] for r in read_rows(os.path.join(seq, "groundtruth.txt"))}
    t_first = min(gt)
    p0 = gt[t_first]
    R_c0_w, c0 = quat_to_R(*p0[3:7]).T, np.array(p0[0:3])
    # The simulator's world (objects.txt) and groundtruth.txt share a frame.
    vel = {}
    for r in read_rows(os.path.join(seq, "gt", "objects.txt")):
        vel[(round(float(r[0]), 6), int(r[1]))] = R_c0_w @ np.array([float(v) for v in r[9:12]])
    assoc = read_rows(os.path.join(seq, "associations.txt"))
    H = W = None
    surf = {}      # t -> {id: (N,3) points in c0}
    visible = {}   # t -> {id: pixels}
    for r in assoc:
        t = round(float(r[0]), 6)
        mp = os.path.join(seq, "gt", "masks", os.path.basename(r[1]))
        if not os.path.exists(mp):
            continue
        m = np.array(Image.open(mp))[::stride, ::stride]
        d = np.array(Image.open(os.path.join(seq, r[3])))[::stride, ::stride].astype(np.float64) / factor
        if H is None:
            H, W = m.shape
            vv, uu = np.mgrid[0:H, 0:W] * stride
        pose = gt.get(t)
        if pose is None:
            continue
        R_wc, c = quat_to_R(*pose[3:7]), np.array(pose[0:3])
        surf[t], visible[t] = {}, {}
        for oid in np.unique(m):
            if oid == 0:
                continue
            sel = (m == oid) & (d > 0)
            visible[t][int(oid)] = int(np.count_nonzero(m == oid)) * stride * stride
            if not sel.any():
                continue
            z = d[sel]
            pc = np.stack([(uu[sel] - cam["cx"]) * z / cam["fx"], (vv[sel] - cam["cy"]) * z / cam["fy"], z], 1)
            pw = pc @ R_wc.T + c
            surf[t][int(oid)] = (pw - c0) @ R_c0_w.T
    reports = []
    with open(os.path.join(out, "mobile_objects.csv")) as f:
        header = f.readline().strip().split(",")
        col = {k: i for i, k in enumerate(header)}
        for line in f:
            v = line.strip().split(",")
            if len(v) != len(header):
                continue
            if "state" in col and v[col["state"]] != "reported":
                continue
            reports.append((round(float(v[0]), 6), int(v[1]), np.array([float(x) for x in v[2:5]]),
                            np.array([float(x) for x in v[5:8]]), int(v[8])))
    per_id = {}
    near_of = []  # (t, id, true id or None, velocity)
    for t, oid, pos, v, npts in reports:
        best, best_d = None, MATCH_RADIUS
        for tid, pts in surf.get(t, {}).items():
            dd = float(np.min(np.linalg.norm(pts - pos, axis=1)))
            if dd <= best_d:
                best, best_d = tid, dd
        near_of.append((t, oid, best, v, npts))
        e = per_id.setdefault(oid, {"reports": 0, "near": 0})
        e["reports"] += 1
        e["near"] += best is not None
    false_ids = sorted(i for i, e in per_id.items() if e["near"] < min(10, e["reports"]))
    true_objects = {}
    times = sorted(visible)
    dt = (times[1] - times[0]) if len(times) > 1 else 1 / 30
    for tid in sorted({i for tv in visible.values() for i in tv}):
        vis_t = [t for t in times if visible[t].get(tid, 0) >= 500]
        segments = 0
        last = None
        for t in vis_t:
            if last is None or t - last > 15 * dt + 1e-6:
                segments += 1
            last = t
        matched = [(t, oid, v) for t, oid, best, v, _ in near_of if best == tid and oid not in false_ids]
        # The object's id in a frame is that of its largest report; a switch is a change of it.
        primary = {}
        for t, oid, best, v, npts in near_of:
            if best == tid and oid not in false_ids and (t not in primary or npts > primary[t][1]):
                primary[t] = (oid, npts)
        switches, prev = 0, None
        for t in sorted(primary):
            if prev is not None and primary[t][0] != prev:
                switches += 1
            prev = primary[t][0]
        duplicates = len(matched) - len(primary)
        verr = []
        for t, oid, v in matched:
            g = vel.get((t, tid))
            if g is not None and np.linalg.norm(g) > 1e-6:
                verr.append(float(np.linalg.norm(v - g) / np.linalg.norm(g)))
        first = min((t for t, _, _ in matched), default=None)
        true_objects[str(tid)] = {
            "visible_frames": len(vis_t), "segments": segments, "detected": bool(matched),
            "reported_frames": len({t for t, _, _ in matched}),
            "ids": sorted({oid for _, oid, _ in matched}), "id_switches": switches,
            "duplicate_reports": duplicates,
            "delay_s": (first - vis_t[0]) if (first is not None and vis_t) else None,
            "median_velocity_error": float(np.median(verr)) if verr else None,
        }
    top = max(per_id, key=lambda i: (per_id[i]["reports"], -i), default=None)
    return {"frames": len(times), "true_objects": true_objects, "false_objects": len(false_ids),
            "top_is_true": top is not None and top not in false_ids,
            "false_ids": {str(i): per_id[i] for i in false_ids}, "ids": len(per_id)}


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "trial":
        r = trial(sys.argv[2], sys.argv[3])
        r["max_drift_m"] = drift(sys.argv[3])
        print(json.dumps(r))
    elif len(sys.argv) == 4 and sys.argv[1] == "objects":
        r = objects_trial(sys.argv[2], sys.argv[3])
        r["max_drift_m"] = drift(sys.argv[3])
        print(json.dumps(r))
    elif len(sys.argv) == 4 and sys.argv[1] == "tables":
        tables(sys.argv[2], sys.argv[3])
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
