%YAML:1.0
# loop_drift: a larger lap than loop.yaml through a bigger, coarser-textured room, with noisier
# depth and colour, so that tracking alone drifts by decimetres before the camera is back at its
# start; the benchmark for loop closing (scripts/loop_bench.sh, docs/loop/).
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: loop_drift
description: "one 40 s lap of a 9 x 7 m room with noisy sensors, back to the start (loop closing)"
frames: 1201                 # one lap of 40 s at 30 fps, plus the frame back at the start
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [9.0, 7.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 11           # seed of every texture
  texels_per_m: 80           # coarser wall texture than the default 200 (fewer corners)
camera_path:
  type: loop                 # one lap of an ellipse
  center: [0.0, 0.0]         # centre of the ellipse (m)
  radii_m: [2.5, 2.0]        # half axes along x and y (m)
  height_m: 1.3              # camera height (m)
  lap_s: 40.0                # time for one lap (s)
  phase_deg: 180.0           # angle on the ellipse at t = 0 (deg)
  pitch_deg: -8.0            # + looks up (deg)
  look: outward              # outward | inward | forward
sensor:
  depth_noise: 4.0           # 4 x the Kinect sigma(z)
  depth_max_m: 4.0           # far walls partly out of range
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
  color_noise: 6.0           # grey levels
  motion_blur_samples: 3     # colour sub-frames over the exposure
objects: []
