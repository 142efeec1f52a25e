#!/usr/bin/env python3
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
"""The browser viewer in a real browser: headless Chromium (software WebGL) through Selenium.

1. live: rgbd_slam --viewer on a synthetic walking sequence, the page open while it runs; at the
   end the page's keyframe, map point and mobile-object counts must equal what the run wrote
   (KeyFrameTrajectory.txt, map.ply, mobile_objects.csv); a screenshot must show the map's colours;
2. replay: OUT/viewer/index.html opened from the file system; the slider moved to an update; the
   frame index, timestamp and pose shown must be that frame's (rgb.txt, CameraTrajectory.txt);
3. the page's own frame rate on a 100,000-point, 1,000-keyframe map (viewer --synthetic-map),
   reported (not a pass/fail figure: speed is never a test condition here);
4. viewer --lcm watching camera_driver -> slam_node -> plane_node over multicast LCM: the page
   shows the pose, trajectory, map points and planes of the running pipeline.

Everything runs inside a private network namespace the test makes (unshare -n; the servers listen
on 127.0.0.1 there), so neither Chromium nor the programs can reach any other network. Exit 77
(skip) when Chromium, chromedriver or Selenium is missing, unless CI=true (then 1).
--bench SEQ --settings FILE: instead, tracking time per frame without any viewer, with the viewer
(server and recording) but no browser, and with a connected browser (also one at nice 19),
interleaved runs, paced at the sequence's rate (see run_bench).
"""
import argparse
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import time
import zlib

SRC = os.environ.get("MOTIONSLAM_SOURCE_DIR",
                     os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


def in_ci():
    return os.environ.get("CI", "").lower() in ("1", "true")


def skip(reason):
    if in_ci():
        print(f"FAIL: CI=true and this test cannot run: {reason}")
        sys.exit(1)
    print(f"SKIPPED: {reason}")
    sys.exit(77)


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def browser(nice=False, work=None):
    """Headless Chromium through chromedriver; nice: at the lowest CPU priority (nice 19)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    if nice:
        wrapper = os.path.join(work, "chromium-nice")
        with open(wrapper, "w") as f:
            f.write(f'#!/bin/sh\nexec nice -n 19 {CHROMIUM} "$@"\n')
        os.chmod(wrapper, 0o755)
        opts.binary_location = wrapper
    for a in ("--headless=new", "--no-sandbox", "--use-angle=swiftshader",
              "--enable-unsafe-swiftshader", "--window-size=1280,800", "--disable-dev-shm-usage",
              "--allow-file-access-from-files", "--disable-background-networking",
              "--disable-component-update", "--no-first-run", "--disable-sync",
              "--disable-default-apps", "--disable-domain-reliability", "--dns-prefetch-disable",
              "--metrics-recording-only", "--no-default-browser-check"):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=opts)


def wait_js(driver, expr, timeout, what):
    t0 = time.time()
    while time.time() - t0 < timeout:
        try:
            if driver.execute_script("return " + expr):
                return
        except Exception:
            pass
        time.sleep(0.2)
    state = driver.execute_script("return window.msv ? window.msv.state : null")
    logs = []
    try:
        logs = driver.get_log("browser")
    except Exception:
        pass
    fail(f"{what}: not true after {timeout} s: {expr}; page state {json.dumps(state)}; "
         f"console {logs[-5:]}")


def read_png_rgb(path):
    """Pixels of an 8-bit RGB/RGBA non-interlaced PNG (what Chromium's screenshots are)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, idat, w, h, ctype = 8, b"", 0, 0, 0
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        chunk = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and ctype in (2, 6) and interlace == 0
        elif kind == b"IDAT":
            idat += chunk
        at += 12 + n
    bpp = 4 if ctype == 6 else 3
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def colour_counts(path, region_width):
    """Pixels of the 3D view (the left `region_width` px) by colour class."""
    w, h, bpp, rows = read_png_rgb(path)
    bg = (21, 23, 26)
    classes = {"map_grey": (128, 128, 128), "ground": (60, 180, 75), "wall": (0, 130, 200),
               "keyframe": (140, 108, 255), "trajectory": (255, 215, 0)}
    counts = {k: 0 for k in classes}
    counts["not_background"] = 0
    for y in range(0, h, 2):
        row = rows[y]
        for x in range(0, min(w, region_width), 2):
            r, g, b = row[x * bpp], row[x * bpp + 1], row[x * bpp + 2]
            if abs(r - bg[0]) + abs(g - bg[1]) + abs(b - bg[2]) > 30:
                counts["not_background"] += 1
            for k, (cr, cg, cb) in classes.items():
                if abs(r - cr) + abs(g - cg) + abs(b - cb) < 40:
                    counts[k] += 1
    counts["sampled"] = ((h + 1) // 2) * ((min(w, region_width) + 1) // 2)
    return counts


def tum_lines(path):
    return [l.split() for l in open(path) if l.strip() and not l.startswith("#")]


def ply_vertices(path):
    with open(path, "rb") as f:
        for line in f:
            line = line.decode("ascii", "replace").strip()
            if line.startswith("element vertex"):
                return int(line.split()[2])
            if line == "end_header":
                break
    return -1


def csv_object_ids(path):
    lines = open(path).read().splitlines()
    head = lines[0].split(",")
    col = head.index("id")
    return {l.split(",")[col] for l in lines[1:] if l.strip()}


def start_program(cmd, log_path):
    log = open(log_path, "w")
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=log, text=True)
    return p, log


def wait_line(p, prefix, timeout):
    t0 = time.time()
    while time.time() - t0 < timeout:
        line = p.stdout.readline()
        if not line:
            if p.poll() is not None:
                fail(f"{p.args[0]} ended ({p.returncode}) before printing '{prefix}'")
            continue
        if line.startswith(prefix):
            return line.strip()
    fail(f"no '{prefix}' line within {timeout} s")


def run_tests(args):
    bin_dir, work = args.bin, args.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    seq, out = os.path.join(work, "seq"), os.path.join(work, "out")
    subprocess.run([os.path.join(bin_dir, "make_sequence"), "--scenario", "walking_xyz", "--out",
                    seq, "--frames", str(args.frames), "--seed", "1"], check=True,
                   stdout=subprocess.DEVNULL)
    port = free_port()
    slam, slam_log = start_program(
        [os.path.join(bin_dir, "rgbd_slam"), "--settings", os.path.join(seq, "settings.yaml"),
         "--sequence", seq, "--out", out, "--quiet", "--realtime", "0.5", "--viewer", str(port),
         "--viewer-hold"], os.path.join(work, "rgbd_slam.log"))
    driver = None
    results = {}
    try:
        url = wait_line(slam, "viewer: http", 60).split()[1]
        driver = browser()
        driver.get(url)
        wait_js(driver, "window.msv && window.msv.state.connected", 30, "connected")
        wait_js(driver, "window.msv.state.frame >= 10 && window.msv.state.points > 0", 120,
                "live updates during the run")
        live_frame = driver.execute_script("return window.msv.state.frame")
        if driver.execute_script("return window.msv.state.final"):
            fail(f"the run had ended before the page saw it (frame {live_frame}): nothing live")
        wait_line(slam, "viewer: serving the final state", 600)
        wait_js(driver, "window.msv.state.final === true", 30, "final state")
        time.sleep(1.0)  # a few rendered frames of the final state
        st = driver.execute_script("return window.msv.state")
        kfs = len(tum_lines(os.path.join(out, "KeyFrameTrajectory.txt")))
        pts = ply_vertices(os.path.join(out, "map.ply"))
        objs = len(csv_object_ids(os.path.join(out, "mobile_objects.csv")))
        print(f"live: page keyframes {st['keyframes']} / KeyFrameTrajectory.txt {kfs}; map points "
              f"{st['points']} / map.ply {pts}; mobile-object ids {st['status'].get('object_ids')}"
              f" (drawn {st['objects_seen']}) / mobile_objects.csv {objs}; first seen at frame "
              f"{live_frame}; {st['updates']} updates ({st['updates_before_final']} during the run), "
              f"{st['bytes']} bytes")
        if st["keyframes"] != kfs:
            fail(f"keyframes: page {st['keyframes']}, KeyFrameTrajectory.txt {kfs}")
        if st["points"] != pts:
            fail(f"map points: page {st['points']}, map.ply {pts}")
        if st["status"].get("object_ids") != objs or st["objects_seen"] > objs:
            fail(f"mobile objects: page {st['status'].get('object_ids')} ids "
                 f"({st['objects_seen']} drawn), mobile_objects.csv {objs}")
        if objs == 0:
            fail("the walking sequence gave no mobile object: nothing to compare")
        shot = os.path.join(work, "viewer_live.png")
        driver.save_screenshot(shot)
        view_w = driver.execute_script("return document.getElementById('view3d').clientWidth")
        c = colour_counts(shot, view_w)
        print(f"screenshot {shot}: {json.dumps(c)}")
        map_px = c["map_grey"] + c["ground"] + c["wall"]
        if (c["not_background"] < 0.01 * c["sampled"] or map_px < 100
                or c["keyframe"] + c["trajectory"] < 20):
            fail(f"the screenshot looks blank: {c}")
        results["live"] = {"keyframes": kfs, "points": pts, "object_ids": objs,
                           "updates": st["updates"], "bytes": st["bytes"], "colours": c}

        # ---- replay from the file system ----
        index = os.path.join(out, "viewer", "index.html")
        if not os.path.isfile(index):
            fail(f"no replay folder: {index}")
        driver.get("file://" + index)
        wait_js(driver, "window.msv && window.msv.state.replay_updates > 0", 60, "replay loaded")
        frames = driver.execute_script("return window.msv.replayFrames()")
        k = len(frames) // 2
        driver.execute_script(
            "const s = document.getElementById('slider'); s.value = String(arguments[0]);"
            "s.dispatchEvent(new Event('input'));", k)
        st = driver.execute_script("return window.msv.state")
        if st["replay_index"] != k or st["frame"] != frames[k]:
            fail(f"slider at {k}: page shows update {st['replay_index']}, frame {st['frame']} "
                 f"(recorded frame {frames[k]})")
        rgb = [l for l in tum_lines(os.path.join(seq, "rgb.txt"))]
        t_frame = float(rgb[st["frame"]][0])
        if abs(st["timestamp"] - t_frame) > 1e-6:
            fail(f"frame {st['frame']}: page timestamp {st['timestamp']}, rgb.txt {t_frame}")
        traj = {round(float(l[0]), 6): [float(v) for v in l[1:4]]
                for l in tum_lines(os.path.join(out, "CameraTrajectory.txt"))}
        want = traj.get(round(t_frame, 6))
        if not st["has_pose"] or want is None:
            fail(f"frame {st['frame']} has no pose in the replay or in CameraTrajectory.txt")
        got = st["pose"][12:15]
        err = sum((a - b) ** 2 for a, b in zip(got, want)) ** 0.5
        print(f"replay: {len(frames)} updates, slider at {k} -> frame {st['frame']}, t "
              f"{st['timestamp']:.6f}, position {got} vs CameraTrajectory {want} ({err:.4f} m)")
        if err > 0.1:  # tracking-time pose against the final, BA-corrected one
            fail(f"replay pose {got} is {err:.3f} m from CameraTrajectory.txt {want}")
        driver.execute_script("window.msv.play()")
        time.sleep(1.0)
        driver.execute_script("window.msv.pause()")
        played = driver.execute_script("return window.msv.state.replay_index")
        if played == k:
            fail(f"play did not move the replay from update {k}")
        # The same folder served by viewer --replay.
        rport = free_port()
        rep, rep_log = start_program([os.path.join(bin_dir, "viewer"), "--replay",
                                      os.path.join(out, "viewer"), "--port", str(rport)],
                                     os.path.join(work, "viewer_replay.log"))
        try:
            driver.get(wait_line(rep, "viewer: http", 30).split()[1])
            wait_js(driver, f"window.msv && window.msv.state.replay_updates === {len(frames)}",
                    60, "viewer --replay")
            served = driver.execute_script("return window.msv.state")
            if served["frame"] != frames[-1]:
                fail(f"viewer --replay opens at frame {served['frame']}, not the last "
                     f"({frames[-1]})")
        finally:
            rep.terminate()
            rep.wait(20)
            rep_log.close()
        results["replay"] = {"updates": len(frames), "slider": k, "frame": st["frame"],
                             "pose_error_m": err}
    finally:
        if driver:
            driver.quit()
        slam.terminate()
        try:
            slam.wait(20)
        except subprocess.TimeoutExpired:
            slam.kill()
        slam_log.close()
    if slam.returncode not in (0, -15):
        fail(f"rgbd_slam exited {slam.returncode} (log {os.path.join(work, 'rgbd_slam.log')})")

    # ---- the page's frame rate on a large map ----
    port = free_port()
    big, big_log = start_program(
        [os.path.join(bin_dir, "viewer"), "--synthetic-map", "100000", "--keyframes", "1000",
         "--port", str(port)], os.path.join(work, "viewer_big.log"))
    driver = None
    try:
        url = wait_line(big, "viewer: http", 30).split()[1]
        driver = browser()
        driver.get(url)
        wait_js(driver, "window.msv.state.points === 100000 && window.msv.state.keyframes === 1000",
                60, "the 100,000-point map")
        # Drawn on every animation frame, as while the user orbits the view (an idle page
        # draws only when something changes).
        driver.execute_script("window.msv.continuous = true")
        time.sleep(1.5)
        fps = []
        for _ in range(5):
            time.sleep(1.1)
            fps.append(driver.execute_script("return window.msv.state.fps"))
        driver.save_screenshot(os.path.join(work, "viewer_100k.png"))
        print(f"page frame rate, 100000 points and 1000 keyframes (headless, SwiftShader): "
              f"{', '.join(f'{f:.1f}' for f in fps)} fps (median {sorted(fps)[2]:.1f})")
        results["large_map_fps"] = fps
    finally:
        if driver:
            driver.quit()
        big.terminate()
        big.wait(20)
        big_log.close()
    results["lcm"] = run_lcm_live(args, seq)
    with open(os.path.join(work, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    print("PASS")


def run_lcm_live(args, seq):
    """viewer --lcm watching a robot pipeline (camera_driver -> slam_node -> plane_node) over
    multicast LCM, all inside this test's private network namespace."""
    bin_dir, work = args.bin, args.work
    subprocess.run(["ip", "route", "add", "224.0.0.0/4", "dev", "lo"], check=False)
    url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
    settings = os.path.join(seq, "settings.yaml")
    port = free_port()
    procs = []
    driver = None
    try:
        view, _ = start_program([os.path.join(bin_dir, "viewer"), "--lcm", "--lcm-url", url,
                                 "--port", str(port)], os.path.join(work, "viewer_lcm.log"))
        procs.append(view)
        page = wait_line(view, "viewer: http", 30).split()[1]
        for name, cmd in (
                ("plane_node", ["plane_node", "--lcm-url", url, "--settings", settings]),
                ("slam_node", ["slam_node", "--lcm-url", url, "--settings", settings]),
                ("camera_driver", ["camera_driver", "--lcm-url", url, "--settings", settings,
                                   "--rate", "0.5", "--preload", seq])):
            cmd[0] = os.path.join(bin_dir, cmd[0])
            p, _ = start_program(cmd, os.path.join(work, name + ".log"))
            procs.append(p)
        driver = browser()
        driver.get(page)
        wait_js(driver, "window.msv && window.msv.state.connected", 30, "LCM viewer connected")
        wait_js(driver, "window.msv.state.trajectory >= 20 && window.msv.state.points > 100 && "
                "window.msv.state.planes > 0 && window.msv.state.status.state === 'OK'", 120,
                "the pipeline's pose, map points and planes in the page")
        st = driver.execute_script("return window.msv.state")
        print(f"lcm: page shows frame {st['frame']}, trajectory {st['trajectory']}, map points "
              f"{st['points']}, planes {st['planes']}, mobile objects {st['objects_seen']} ids, "
              f"state {st['status'].get('state')}, {st['updates']} updates, {st['bytes']} bytes")
        driver.save_screenshot(os.path.join(work, "viewer_lcm.png"))
        return {"frame": st["frame"], "trajectory": st["trajectory"], "points": st["points"],
                "planes": st["planes"]}
    finally:
        if driver:
            driver.quit()
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()


def tracking_median(out):
    with open(os.path.join(out, "timings.json")) as f:
        return json.load(f)["stages"]["tracking"]["median"]


def run_bench(args):
    """Tracking time with the viewer and a connected browser against without any viewer, on a
    real sequence, runs interleaved, paced like a camera (--realtime 1)."""
    bin_dir, work = args.bin, args.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    sets = [a for kv in args.set for a in ("--set", kv)]
    rows = []
    modes = tuple(args.modes.split(","))
    for r in range(args.runs):
        for mode in modes:
            out = os.path.join(work, f"{mode}-{r}")
            cmd = [os.path.join(bin_dir, "rgbd_slam"), "--settings", args.settings, "--sequence",
                   args.bench, "--out", out, "--quiet", "--realtime", "1"]
            driver = None
            if mode == "none":
                cmd.append("--no-viewer-record")
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            elif mode == "viewer":  # the server and the recording, no browser
                subprocess.run(cmd + ["--viewer", "0"] + sets, check=True,
                               stdout=subprocess.DEVNULL)
            else:
                driver = browser(nice=mode == "browser_nice", work=work)
                port = free_port()
                slam, log = start_program(cmd + ["--viewer", str(port), "--viewer-hold"] + sets,
                                          os.path.join(work, f"{mode}-{r}.log"))
                url = wait_line(slam, "viewer: http", 60).split()[1]
                driver.get(url)
                wait_line(slam, "viewer: serving the final state", 600)
                driver.quit()
                slam.terminate()
                slam.wait(20)
                log.close()
            row = {"mode": mode, "run": r, "tracking_median_ms": tracking_median(out)}
            with open(os.path.join(out, "ate.json")) as f:
                row["ate_m"] = json.load(f)["ate"]["rmse"]
            if mode != "none":
                with open(os.path.join(out, "viewer_stats.json")) as f:
                    v = json.load(f)
                row.update(bytes_sent=v["bytes_sent"], updates_sent=v["updates_sent"],
                           frames_built=v["frames_built"], build_ms=v["build_ms"]["median"],
                           offer_ms=v["offer_ms"]["median"],
                           snapshot_ms=v["snapshot_ms"]["median"])
            rows.append(row)
            print(json.dumps(row), flush=True)
    def med(m):
        return sorted(x["tracking_median_ms"] for x in rows if x["mode"] == m)[args.runs // 2]
    b = [x for x in rows if x["mode"] == "browser"]
    summary = {"tracking_median_ms": {m: med(m) for m in modes},
               "ratio_to_none": {m: med(m) / med("none") for m in modes},
               "bytes_per_frame": sum(x["bytes_sent"] for x in b) / sum(x["frames_built"] for x in b)}
    print(json.dumps(summary))
    with open(os.path.join(work, "bench.json"), "w") as f:
        json.dump({"rows": rows, "summary": summary}, f, indent=1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--bin", required=True, help="folder with rgbd_slam, make_sequence, viewer")
    ap.add_argument("--work", required=True, help="scratch folder (emptied)")
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--bench", metavar="SEQ", help="benchmark mode on the TUM-layout folder SEQ")
    ap.add_argument("--settings", help="with --bench: the settings file")
    ap.add_argument("--runs", type=int, default=3, help="with --bench: runs of each mode")
    ap.add_argument("--modes", default="none,viewer,browser_nice,browser",
                    help="with --bench: none (no viewer), viewer (server and recording, no "
                    "browser), browser_nice (a browser at nice 19), browser")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="with --bench: a setting for the runs with the viewer")
    ap.add_argument("--in-netns", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    for path, what in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not os.path.exists(path):
            skip(f"{path} is missing (Debian package {what}; scripts/setup_deps.sh installs it)")
    try:
        import selenium  # noqa: F401
    except ImportError:
        skip("python3-selenium is missing (scripts/setup_deps.sh installs it)")
    if not args.in_netns:
        # Into a private network namespace: loopback only, nothing can leave this machine.
        try:
            probe = subprocess.run(["unshare", "-n", "true"], stderr=subprocess.PIPE, text=True)
        except FileNotFoundError:
            skip("unshare is missing (util-linux)")
        if probe.returncode != 0:
            skip(f"cannot make a private network namespace (unshare -n: {probe.stderr.strip()}; "
                 "needs root)")
        me = [sys.executable, os.path.abspath(__file__)] + sys.argv[1:] + ["--in-netns"]
        cmd = ["unshare", "-n", "sh", "-c", 'ip link set lo up && exec "$@"', "sh"] + me
        sys.exit(subprocess.run(cmd).returncode)
    if args.bench:
        run_bench(args)
    else:
        run_tests(args)


if __name__ == "__main__":
    main()
