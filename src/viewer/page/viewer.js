// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The motionslam browser viewer: applies the server's binary updates (live, over /ws) or a
// recorded run's (replay, stream.js) to a three.js scene and the frame panel. The wire format is
// described in include/motionslam/viewer/scene.h. window.msv exposes the state for tests.
(function () {
  'use strict';

  const MAGIC = 0x3156534D;
  const SEC = {
    Status: 1, Reset: 2, Pose: 3, KeyframesUpsert: 4, KeyframesRemove: 5, PointsUpsert: 6,
    PointsRemove: 7, Trajectory: 8, GroundTruth: 9, Image: 10, Keypoints: 11, Objects: 12,
    Planes: 13, Loops: 14,
  };
  const KIND = [
    ['unmatched', '#9a9a9a'], ['tracked (static)', '#3cb44b'], ['rotation outlier', '#ffe119'],
    ['position outlier', '#f58231'], ['dynamic (by filter)', '#e6194b'],
    ['mobile-object point', '#42d4f4'],
  ];
  // Dynamic keypoints by the filter that marked them (FilterId order).
  const FILTER_COLOURS = ['#e6194b', '#e6194b', '#f032e6', '#911eb4', '#469990', '#008080',
    '#9a6324', '#800000', '#ffffff'];
  // Plane labels (PlaneLabel order: unlabelled, ground, wall, horizontal), as map.ply colours them.
  const PLANE = [['unlabelled plane', 0xf032e6], ['ground', 0x3cb44b], ['wall', 0x0082c8],
    ['horizontal', 0xf58230]];
  const COLOURS = { keyframe: 0x8c6cff, camera: 0xff3030, trajectory: 0xffd700,
    groundtruth: 0xbbbbbb, loop: 0xff4040, object: 0x42d4f4 };

  const state = {
    mode: window.MSV_REPLAY ? 'replay' : 'live', connected: false, updates: 0, bytes: 0,
    frame: -1, has_pose: false, pose: null, timestamp: 0, keyframes: 0, points: 0,
    trajectory: 0, groundtruth: 0, objects_now: 0, objects_seen: 0, planes: 0, loops: 0,
    status: {}, fps: 0, final: false, replay_updates: 0, replay_index: -1, errors: 0,
    updates_before_final: 0, apply_ms: {},
  };
  const seenObjects = new Set();

  // ---- three.js scene ----
  const host = document.getElementById('view3d');
  const renderer = new THREE.WebGLRenderer({ antialias: false });
  renderer.setPixelRatio(1);
  renderer.setClearColor(0x15171a);
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(60, 1, 0.01, 2000);
  camera.up.set(0, -1, 0);  // the map's frame is the first camera's: y points down
  camera.position.set(0, -2.5, -3.5);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0, 1.5);
  controls.update();

  const layers = {
    points: new THREE.Group(), keyframes: new THREE.Group(), trajectory: new THREE.Group(),
    groundtruth: new THREE.Group(), objects: new THREE.Group(), planes: new THREE.Group(),
  };
  for (const k in layers) scene.add(layers[k]);

  // Map points by id in growable typed arrays (a removed point's slot takes the last point).
  const points = {
    cap: 0, n: 0, pos: null, col: null, ids: null, index: new Map(), obj: null,
    ensure(extra) {
      if (this.n + extra <= this.cap) return;
      let cap = Math.max(1024, this.cap);
      while (cap < this.n + extra) cap *= 2;
      const pos = new Float32Array(cap * 3), col = new Uint8Array(cap * 3);
      const ids = new Uint32Array(cap);
      if (this.pos) { pos.set(this.pos); col.set(this.col); ids.set(this.ids); }
      this.pos = pos; this.col = col; this.ids = ids; this.cap = cap;
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      g.setAttribute('color', new THREE.BufferAttribute(col, 3, true));
      if (!this.obj) {
        const m = new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors: THREE.VertexColors });
        this.obj = new THREE.Points(g, m);
        this.obj.frustumCulled = false;
        layers.points.add(this.obj);
      } else {
        this.obj.geometry.dispose();
        this.obj.geometry = g;
      }
    },
    upsert(id, x, y, z, r, gg, b) {
      let i = this.index.get(id);
      if (i === undefined) { i = this.n++; this.index.set(id, i); this.ids[i] = id; }
      this.pos[3 * i] = x; this.pos[3 * i + 1] = y; this.pos[3 * i + 2] = z;
      this.col[3 * i] = r; this.col[3 * i + 1] = gg; this.col[3 * i + 2] = b;
    },
    remove(id) {
      const i = this.index.get(id);
      if (i === undefined) return;
      const last = this.n - 1;
      if (i !== last) {
        for (let c = 0; c < 3; ++c) {
          this.pos[3 * i + c] = this.pos[3 * last + c];
          this.col[3 * i + c] = this.col[3 * last + c];
        }
        this.ids[i] = this.ids[last];
        this.index.set(this.ids[i], i);
      }
      this.index.delete(id);
      this.n = last;
    },
    clear() { this.n = 0; this.index.clear(); },
    commit() {
      if (!this.obj) return;
      this.obj.geometry.attributes.position.needsUpdate = true;
      this.obj.geometry.attributes.color.needsUpdate = true;
      this.obj.geometry.setDrawRange(0, this.n);
      this.obj.material.size = this.n > 50000 ? 1 : 2;  // dense maps: 1 px points draw faster
      state.points = this.n;
      if (!userMoved && this.n >= 200 && (!viewFitted || performance.now() - lastFit > 1000)) fitView();
    },
  };

  // The first map that arrives is framed once (until the user moves the view).
  let viewFitted = false, userMoved = false, lastFit = 0;
  controls.addEventListener('start', () => { userMoved = true; });
  function fitView() {
    // The middle of the points' and the keyframes' centres; the eye above and behind the
    // cameras (the map's y points down), far enough to hold their spread.
    const mean = (list) => {
      const c = new THREE.Vector3();
      for (const p of list) c.add(p);
      return list.length ? c.divideScalar(list.length) : c;
    };
    const pts = [];
    const step = Math.max(1, Math.floor(points.n / 5000));
    for (let i = 0; i < points.n; i += step) pts.push(new THREE.Vector3(points.pos[3 * i], points.pos[3 * i + 1], points.pos[3 * i + 2]));
    const kfs = [];
    for (const T of keyframes.values()) kfs.push(new THREE.Vector3(T[12], T[13], T[14]));
    const c = kfs.length ? mean([mean(pts), mean(kfs)]) : mean(pts);
    let r = 0;
    for (const p of pts) r += p.distanceToSquared(c);
    r = Math.max(0.5, Math.sqrt(r / Math.max(1, pts.length)));
    controls.target.copy(c);
    camera.position.set(c.x, c.y - 0.7 * r, c.z - 1.3 * r);
    controls.update();
    viewFitted = true;
    lastFit = performance.now();
  }

  const keyframes = new Map();  // id -> Float32Array(16), T_wc column-major
  let keyframesDirty = false, pointsDirty = false;
  let sceneDirty = true, statusDirty = true, frameDirty = false;  // what the next paint draws
  let loops = [];
  let trajectory = new Float32Array(0), trajectoryN = 0;
  let current = null;  // T_wc of the newest frame
  const trails = new Map();  // object id -> [x, y, z, ...]

  // Materials are made once per kind and colour and never disposed: a disposed material's shader
  // program is released, and compiling it again for the next update costs far more than the
  // update itself (tens of milliseconds in a software-rendered browser).
  const materials = new Map();
  function material(key, make) {
    let m = materials.get(key);
    if (!m) { m = make(); materials.set(key, m); }
    return m;
  }
  const lineMaterial = (colour) => material('line' + colour, () => new THREE.LineBasicMaterial({ color: colour }));
  const coneGeometry = new THREE.ConeBufferGeometry(0.03, 0.08, 8);
  coneGeometry.translate(0, -0.04, 0);  // the tip at the origin

  function lineObject(positions, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    return new THREE.LineSegments(g, lineMaterial(colour));
  }
  function polyline(positions, n, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.setDrawRange(0, n);
    const l = new THREE.Line(g, lineMaterial(colour));
    l.frustumCulled = false;
    return l;
  }
  function clearGroup(g) {  // geometries are per object; materials are shared (above)
    while (g.children.length) {
      const c = g.children.pop();
      c.traverse((o) => { if (o.geometry && o.geometry !== coneGeometry) o.geometry.dispose(); });
    }
  }
  // Frustum edges of a camera pose (16 vertices) written at out[at..].
  function frustum(T, s, out, at) {
    const w = s, h = 0.75 * s, d = 0.8 * s;
    const local = [[0, 0, 0], [-w, -h, d], [w, -h, d], [w, h, d], [-w, h, d]];
    const p = local.map(([x, y, z]) => [
      T[0] * x + T[4] * y + T[8] * z + T[12], T[1] * x + T[5] * y + T[9] * z + T[13],
      T[2] * x + T[6] * y + T[10] * z + T[14]]);
    const edges = [[0, 1], [0, 2], [0, 3], [0, 4], [1, 2], [2, 3], [3, 4], [4, 1]];
    for (const [a, b] of edges) {
      out.set(p[a], at); out.set(p[b], at + 3); at += 6;
    }
    return at;
  }
  function rebuildKeyframes() {
    clearGroup(layers.keyframes);
    const pos = new Float32Array(keyframes.size * 48);
    let at = 0;
    for (const T of keyframes.values()) at = frustum(T, 0.04, pos, at);
    if (keyframes.size) layers.keyframes.add(lineObject(pos, COLOURS.keyframe));
    const lp = [];
    for (const [a, b] of loops) {
      const A = keyframes.get(a), B = keyframes.get(b);
      if (A && B) lp.push(A[12], A[13], A[14], B[12], B[13], B[14]);
    }
    if (lp.length) layers.keyframes.add(lineObject(new Float32Array(lp), COLOURS.loop));
    if (current) {
      const c = new Float32Array(48);
      frustum(current, 0.1, c, 0);
      layers.keyframes.add(lineObject(c, COLOURS.camera));
    }
    state.keyframes = keyframes.size;
    keyframesDirty = false;
  }
  let trajectoryLine = null;
  function setTrajectory(start, xyz) {
    const n = start + xyz.length / 3;
    if (trajectory.length < n * 3) {
      const t = new Float32Array(Math.max(n * 3 * 2, 3072));
      t.set(trajectory.subarray(0, start * 3));
      trajectory = t;
      if (trajectoryLine) { layers.trajectory.remove(trajectoryLine); trajectoryLine.geometry.dispose(); }
      trajectoryLine = polyline(trajectory, n, COLOURS.trajectory);
      layers.trajectory.add(trajectoryLine);
    }
    trajectory.set(xyz, start * 3);
    trajectoryN = n;
    trajectoryLine.geometry.attributes.position.needsUpdate = true;
    trajectoryLine.geometry.setDrawRange(0, n);
    state.trajectory = n;
  }
  function setGroundTruth(xyz) {
    clearGroup(layers.groundtruth);
    layers.groundtruth.add(polyline(new Float32Array(xyz), xyz.length / 3, COLOURS.groundtruth));
    state.groundtruth = xyz.length / 3;
  }
  function boxEdges(mn, mx) {
    const c = [];
    for (let i = 0; i < 8; ++i) c.push([i & 1 ? mx[0] : mn[0], i & 2 ? mx[1] : mn[1], i & 4 ? mx[2] : mn[2]]);
    const e = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];
    const out = new Float32Array(72);
    e.forEach(([a, b], k) => { out.set(c[a], 6 * k); out.set(c[b], 6 * k + 3); });
    return out;
  }
  function setObjects(buf, off) {
    clearGroup(layers.objects);
    const dv = new DataView(buf);
    const n = dv.getUint32(off, true);
    const ids = new Uint32Array(buf, off + 4, n);
    const data = new Float32Array(buf, off + 4 + 4 * n, 12 * n);
    const np = new Uint32Array(buf, off + 4 + 52 * n, n);
    let pts = off + 4 + 56 * n;
    const live = new Set();
    for (let i = 0; i < n; ++i) {
      const d = data.subarray(12 * i, 12 * i + 12);
      const id = ids[i];
      live.add(id);
      seenObjects.add(id);
      const g = new THREE.Group();
      g.add(lineObject(boxEdges([d[6], d[7], d[8]], [d[9], d[10], d[11]]), COLOURS.object));
      const v = new THREE.Vector3(d[3], d[4], d[5]);
      const speed = v.length();
      if (speed > 1e-4) {  // velocity arrow: the distance covered in one second
        const from = new THREE.Vector3(d[0], d[1], d[2]);
        const to = from.clone().add(v);
        g.add(lineObject(new Float32Array([from.x, from.y, from.z, to.x, to.y, to.z]), 0xff00ff));
        const head = new THREE.Mesh(coneGeometry, material('cone', () => new THREE.MeshBasicMaterial({ color: 0xff00ff })));
        head.position.copy(to);
        head.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), v.clone().normalize());
        g.add(head);
      }
      if (np[i]) {
        const pg = new THREE.BufferGeometry();
        pg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(buf.slice(pts, pts + 12 * np[i])), 3));
        g.add(new THREE.Points(pg, material('objpoints', () => new THREE.PointsMaterial({ size: 4, sizeAttenuation: false, color: COLOURS.object }))));
      }
      pts += 12 * np[i];
      let t = trails.get(id);
      if (!t) { t = []; trails.set(id, t); }
      t.push(d[0], d[1], d[2]);
      if (t.length > 600) t.splice(0, t.length - 600);
      if (t.length >= 6) g.add(polyline(new Float32Array(t), t.length / 3, 0xff00ff));
      layers.objects.add(g);
    }
    for (const id of Array.from(trails.keys())) if (!live.has(id)) trails.delete(id);
    state.objects_now = n;
    state.objects_seen = seenObjects.size;
  }
  function setPlanes(buf, off) {
    clearGroup(layers.planes);
    const n = new DataView(buf).getUint32(off, true);
    const labels = new Uint8Array(buf, off + 4, n);
    const f = new Float32Array(buf, off + 4 + ((n + 3) & ~3), 18 * n);
    for (let i = 0; i < n; ++i) {
      const d = f.subarray(18 * i, 18 * i + 18);
      const geo = new THREE.PlaneGeometry(2 * d[15], 2 * d[16]);
      const colour = (PLANE[labels[i]] || PLANE[0])[1];
      const mesh = new THREE.Mesh(geo, material('plane' + colour, () => new THREE.MeshBasicMaterial({
        color: colour, transparent: true, opacity: 0.18, side: THREE.DoubleSide, depthWrite: false })));
      const m = new THREE.Matrix4().makeBasis(new THREE.Vector3(d[6], d[7], d[8]),
        new THREE.Vector3(d[9], d[10], d[11]), new THREE.Vector3(d[12], d[13], d[14]));
      m.setPosition(new THREE.Vector3(d[3], d[4], d[5]));
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(m);
      layers.planes.add(mesh);
    }
    state.planes = n;
  }

  // ---- the frame panel ----
  const frameCanvas = document.getElementById('frame');
  // A small canvas drawn on the CPU: cheaper than a GPU-backed one with a software GL, and no
  // worse with a GPU.
  const fctx = frameCanvas.getContext('2d', { willReadFrequently: true });
  let frameImage = null, frameKeypoints = null, frameScale = 1, frameToken = 0;
  function drawFrame() {
    if (frameImage) {
      if (frameCanvas.width !== frameImage.width || frameCanvas.height !== frameImage.height) {
        frameCanvas.width = frameImage.width; frameCanvas.height = frameImage.height;
      }
      fctx.drawImage(frameImage, 0, 0);
    }
    if (!frameKeypoints) return;
    const { uv, kind, filter } = frameKeypoints;
    // One path per colour: a handful of fills instead of one per keypoint.
    const byColour = new Map();
    for (let i = 0; i < kind.length; ++i) {
      const c = kind[i] === 4 ? (FILTER_COLOURS[filter[i]] || KIND[4][1]) : (KIND[kind[i]] || KIND[0])[1];
      let list = byColour.get(c);
      if (!list) { list = []; byColour.set(c, list); }
      list.push(i);
    }
    for (const [c, list] of byColour) {
      fctx.fillStyle = c;
      fctx.beginPath();
      for (const i of list) fctx.rect(uv[2 * i] * frameScale - 1.5, uv[2 * i + 1] * frameScale - 1.5, 3, 3);
      fctx.fill();
    }
  }
  function setImage(buf, off) {
    const dv = new DataView(buf);
    const w = dv.getUint32(off, true), full = dv.getUint32(off + 8, true);
    const len = dv.getUint32(off + 12, true);
    frameScale = full ? w / full : 1;
    const token = ++frameToken;
    const blob = new Blob([new Uint8Array(buf, off + 16, len)], { type: 'image/jpeg' });
    createImageBitmap(blob).then((bmp) => {
      if (token !== frameToken) return;
      frameImage = bmp; frameDirty = true;
    }).catch(() => { state.errors++; });
  }

  // ---- applying one update ----
  function clearAll() {
    points.clear(); points.commit();
    keyframes.clear(); keyframesDirty = true; loops = [];
    trajectoryN = 0; if (trajectoryLine) trajectoryLine.geometry.setDrawRange(0, 0); state.trajectory = 0;
    clearGroup(layers.objects); clearGroup(layers.planes); trails.clear(); state.planes = 0;
    seenObjects.clear(); state.objects_seen = 0; state.objects_now = 0;
  }
  function apply(buf, withImage) {
    const dv = new DataView(buf);
    if (buf.byteLength < 8 || dv.getUint32(0, true) !== MAGIC) { state.errors++; return; }
    const nSections = dv.getUint32(4, true);
    let at = 8;
    pointsDirty = false;
    for (let s = 0; s < nSections && at + 8 <= buf.byteLength; ++s) {
      const type = dv.getUint32(at, true), len = dv.getUint32(at + 4, true);
      const off = at + 8;
      at = off + ((len + 3) & ~3);
      const t0 = performance.now();
      handleSection(type, buf, dv, off, len, withImage);
      state.apply_ms[type] = (state.apply_ms[type] || 0) + performance.now() - t0;
    }
    const t1 = performance.now();
    if (pointsDirty) points.commit();
    if (keyframesDirty) rebuildKeyframes();
    sceneDirty = true;
    statusDirty = true;
    state.apply_ms.commit = (state.apply_ms.commit || 0) + performance.now() - t1;
  }
  function handleSection(type, buf, dv, off, len, withImage) {
    {
      switch (type) {
        case SEC.Reset: clearAll(); break;
        case SEC.Status: {
          const text = new TextDecoder().decode(new Uint8Array(buf, off, len));
          try { state.status = JSON.parse(text); state.final = !!state.status.final; } catch (e) { state.errors++; }
          break;
        }
        case SEC.Pose: {
          state.frame = dv.getUint32(off, true);
          state.has_pose = dv.getUint32(off + 4, true) === 1;
          state.timestamp = dv.getFloat64(off + 8, true);
          const T = new Float32Array(buf.slice(off + 16, off + 80));
          state.pose = Array.from(T);
          if (state.has_pose) { current = T; keyframesDirty = true; }
          break;
        }
        case SEC.KeyframesUpsert: {
          const n = dv.getUint32(off, true);
          const ids = new Uint32Array(buf, off + 4, n);
          const T = new Float32Array(buf, off + 4 + 4 * n, 16 * n);
          for (let i = 0; i < n; ++i) keyframes.set(ids[i], T.slice(16 * i, 16 * i + 16));
          keyframesDirty = true;
          break;
        }
        case SEC.KeyframesRemove: {
          const n = dv.getUint32(off, true);
          const ids = new Uint32Array(buf, off + 4, n);
          for (let i = 0; i < n; ++i) keyframes.delete(ids[i]);
          keyframesDirty = true;
          break;
        }
        case SEC.PointsUpsert: {
          const n = dv.getUint32(off, true);
          points.ensure(n);
          const ids = new Uint32Array(buf, off + 4, n);
          const xyz = new Float32Array(buf, off + 4 + 4 * n, 3 * n);
          const rgb = new Uint8Array(buf, off + 4 + 16 * n, 3 * n);
          for (let i = 0; i < n; ++i)
            points.upsert(ids[i], xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
          pointsDirty = true;
          break;
        }
        case SEC.PointsRemove: {
          const n = dv.getUint32(off, true);
          const ids = new Uint32Array(buf, off + 4, n);
          for (let i = 0; i < n; ++i) points.remove(ids[i]);
          pointsDirty = true;
          break;
        }
        case SEC.Trajectory: {
          const start = dv.getUint32(off, true), n = dv.getUint32(off + 4, true);
          setTrajectory(start, new Float32Array(buf, off + 8, 3 * n));
          break;
        }
        case SEC.GroundTruth: {
          const n = dv.getUint32(off, true);
          setGroundTruth(new Float32Array(buf, off + 4, 3 * n));
          break;
        }
        case SEC.Image: if (withImage) setImage(buf, off); break;
        case SEC.Keypoints: {
          if (!withImage) break;
          const n = dv.getUint32(off, true);
          frameKeypoints = {
            uv: new Float32Array(buf.slice(off + 4, off + 4 + 8 * n)),
            kind: new Uint8Array(buf.slice(off + 4 + 8 * n, off + 4 + 9 * n)),
            filter: new Uint8Array(buf.slice(off + 4 + 9 * n, off + 4 + 10 * n)),
          };
          frameDirty = true;
          break;
        }
        case SEC.Objects: setObjects(buf, off); break;
        case SEC.Planes: setPlanes(buf, off); break;
        case SEC.Loops: {
          const n = dv.getUint32(off, true);
          const p = new Uint32Array(buf, off + 4, 2 * n);
          loops = [];
          for (let i = 0; i < n; ++i) loops.push([p[2 * i], p[2 * i + 1]]);
          state.loops = n;
          keyframesDirty = true;
          break;
        }
        default: break;  // a newer server's section: skipped
      }
    }
  }

  // ---- status, legend, layers ----
  const statusEl = document.getElementById('status');
  function showStatus() {
    const s = state.status;
    const conn = state.mode === 'live' ? (state.connected ? 'live' : 'disconnected') : 'replay';
    statusEl.textContent =
      `${conn}  ${s.state || '-'}${s.final ? ' (final)' : ''}\n` +
      `frame ${state.frame + 1}/${s.frames || '?'}  ${(s.fps || 0).toFixed(1)} fps  tracked ${s.tracked || 0}\n` +
      `keyframes ${state.keyframes}  map points ${state.points}  loops ${state.loops}\n` +
      `mobile objects ${state.objects_now} now, ${s.object_ids || state.objects_seen} ids  3D drawn ${state.fps.toFixed(0)}/s`;
  }
  function legendRow(colour, text) {
    const c = typeof colour === 'number' ? '#' + colour.toString(16).padStart(6, '0') : colour;
    return `<div><span class="sw" style="background:${c}"></span>${text}</div>`;
  }
  (function legend() {
    let h = '<b>Keypoints</b>';
    KIND.forEach(([t, c]) => { h += legendRow(c, t); });
    h += '<b>Map points (plane label)</b>';
    PLANE.forEach(([t, c]) => { h += legendRow(c, t); });
    h += legendRow('#808080', 'not on a plane');
    h += '<b>Lines</b>' + legendRow(COLOURS.keyframe, 'keyframes') + legendRow(COLOURS.camera, 'current camera') +
      legendRow(COLOURS.trajectory, 'trajectory') + legendRow(COLOURS.groundtruth, 'ground truth') +
      legendRow(COLOURS.loop, 'loop closures') + legendRow(COLOURS.object, 'mobile object (box, points)') +
      legendRow(0xff00ff, 'velocity arrow, trail');
    document.getElementById('legend').innerHTML = h;
  })();
  document.querySelectorAll('[data-layer]').forEach((el) => {
    el.addEventListener('change', () => { layers[el.dataset.layer].visible = el.checked; });
  });
  const follow = document.getElementById('follow');

  // ---- painting, and the page's own frame rate ----
  // Updates are applied as they arrive (cheap); the page is painted (status line, frame panel, 3D
  // view) at most PAINT_HZ times a second, and on every animation frame while the user drags
  // the view. Each painted frame costs the browser's compositor and GL (on a software renderer
  // tens of milliseconds of CPU, taken from tracking when the browser runs on the SLAM
  // computer); an idle page paints nothing. msv.continuous paints every animation frame (to
  // measure the frame rate, as while orbiting).
  const PAINT_HZ = Number(new URLSearchParams(location.search).get('paint')) || 10;  // ?paint=N
  let frames = 0, fpsT0 = performance.now(), lastPaint = -1e9, dragging = false;
  controls.addEventListener('start', () => { dragging = true; });
  controls.addEventListener('end', () => { dragging = false; sceneDirty = true; });
  controls.addEventListener('change', () => { sceneDirty = true; });
  document.querySelectorAll('[data-layer], #follow').forEach((el) => {
    el.addEventListener('change', () => { sceneDirty = true; });
  });
  function resize() {
    const w = host.clientWidth, h = host.clientHeight;
    if (renderer.domElement.width !== w || renderer.domElement.height !== h) {
      renderer.setSize(w, h, false);
      renderer.domElement.style.width = w + 'px'; renderer.domElement.style.height = h + 'px';
      camera.aspect = w / Math.max(1, h); camera.updateProjectionMatrix();
    }
  }
  function render(now) {
    requestAnimationFrame(render);
    if (now - fpsT0 >= 1000) {
      state.fps = frames * 1000 / (now - fpsT0);
      frames = 0; fpsT0 = now;
      statusDirty = true;
    }
    const continuous = window.msv.continuous;
    if (!continuous && !dragging && now - lastPaint < 1000 / PAINT_HZ) return;
    if (!continuous && !sceneDirty && !statusDirty && !frameDirty) return;
    lastPaint = now;
    if (statusDirty) { showStatus(); statusDirty = false; }
    if (frameDirty) { drawFrame(); frameDirty = false; }
    if (!sceneDirty && !continuous) return;
    sceneDirty = false;
    resize();
    if (follow.checked && current) {
      const T = new THREE.Matrix4().fromArray(current);
      const eye = new THREE.Vector3(0, -0.6, -1.6).applyMatrix4(T);
      const at = new THREE.Vector3(0, 0, 1.0).applyMatrix4(T);
      camera.position.copy(eye); controls.target.copy(at);
    }
    controls.update();
    sceneDirty = false;  // controls.update() may report the change it just made
    renderer.render(scene, camera);
    ++frames;
  }

  // ---- live: the WebSocket ----
  function connect() {
    const ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => { state.connected = true; statusDirty = true; };
    ws.onmessage = (ev) => {
      state.updates++; state.bytes += ev.data.byteLength;
      apply(ev.data, true);
      if (!state.final) state.updates_before_final++;
    };
    ws.onclose = () => { state.connected = false; statusDirty = true; setTimeout(connect, 1000); };
  }

  // ---- replay: stream.js ----
  const replay = { buffers: [], frames: [], index: -1, timer: null };
  function decodeBase64(s) {
    const bin = atob(s);
    const u = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) u[i] = bin.charCodeAt(i);
    return u.buffer;
  }
  function frameOf(buf) {
    const dv = new DataView(buf);
    const n = dv.getUint32(4, true);
    let at = 8;
    for (let s = 0; s < n; ++s) {
      const type = dv.getUint32(at, true), len = dv.getUint32(at + 4, true);
      if (type === SEC.Pose) return dv.getUint32(at + 8, true);
      at += 8 + ((len + 3) & ~3);
    }
    return -1;
  }
  const slider = document.getElementById('slider');
  const replayLabel = document.getElementById('replay-frame');
  function seek(k) {
    k = Math.max(0, Math.min(replay.buffers.length - 1, k | 0));
    if (k < replay.index) { clearAll(); replay.index = -1; }
    for (let i = replay.index + 1; i <= k; ++i) apply(replay.buffers[i], i === k);
    replay.index = k;
    state.replay_index = k;
    slider.value = String(k);
    replayLabel.textContent = `update ${k + 1}/${replay.buffers.length}, frame ${state.frame}`;
  }
  function pause() {
    if (replay.timer) clearInterval(replay.timer);
    replay.timer = null;
    document.getElementById('play').textContent = 'play';
  }
  function play() {
    if (replay.timer) return;
    if (replay.index >= replay.buffers.length - 1) seek(0);
    document.getElementById('play').textContent = 'pause';
    replay.timer = setInterval(() => {
      if (replay.index >= replay.buffers.length - 1) { pause(); return; }
      seek(replay.index + 1);
    }, 1000 / 30);
  }
  if (state.mode === 'replay') {
    replay.buffers = window.MSV_REPLAY.map(decodeBase64);
    // An update without a frame (the final map and status) shows the frame before it.
    replay.frames = replay.buffers.map(frameOf);
    for (let i = 1; i < replay.frames.length; ++i)
      if (replay.frames[i] < 0) replay.frames[i] = replay.frames[i - 1];
    state.replay_updates = replay.buffers.length;
    document.getElementById('replay').hidden = false;
    slider.max = String(Math.max(0, replay.buffers.length - 1));
    slider.addEventListener('input', () => { pause(); seek(Number(slider.value)); });
    document.getElementById('play').addEventListener('click', () => (replay.timer ? pause() : play()));
    if (replay.buffers.length) seek(replay.buffers.length - 1);
  } else {
    connect();
  }

  window.msv = { state, seek, play, pause, replayFrames: () => replay.frames.slice(),
    continuous: false,
    pixelRatio: (r) => { renderer.setPixelRatio(r); renderer.setSize(host.clientWidth, host.clientHeight, false); sceneDirty = true; } };
  window.addEventListener('resize', () => { sceneDirty = true; });
  requestAnimationFrame(render);
})();
