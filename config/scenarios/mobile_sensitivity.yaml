%YAML:1.0
# mobile_sensitivity: the report's Table I set-up. A ground robot's camera drives forward at
# 2 cm/s while one textured box crosses its view at right angles at 1 cm/s, 1.5 m ahead; the
# robot then drives on (mobile_eval.sh runs it with seeds 1-10).
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: mobile_sensitivity
description: "robot camera 2 cm/s forward, one textured box crossing at 1 cm/s, 1.5 m ahead"
frames: 180                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 1                      # seed of all noise [0, 2147483647]
png_compression: 0           # fastest writes (the evaluation deletes the sequence after use)
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 8            # seed of every texture
camera_path:
  type: robot                # a ground robot looking along its path
  waypoints: [[-2.0, 0.0], [0.5, 0.0]]  # [x, y] (m)
  speed_mps: 0.02            # 2 cm/s
  repeat: none               # none | loop | pingpong
  height_m: 0.6              # camera height (m)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  - kind: box                # person | box | pushed_box
    class: suitcase          # semantic class (one word)
    size: [0.30, 0.20, 0.35] # extent along its own x (direction of motion), y, z (m)
    motion: crossing         # crosses the initial view at right angles
    distance_m: 1.5          # ahead of the initial camera centre (m)
    speed_mps: 0.01          # 1 cm/s
    cross_time_s: -1         # on the optical axis mid-sequence
    direction: left_to_right # left_to_right | right_to_left (in the image)
    elevation_m: 0.42        # bottom above the floor (m): centred at the camera's height
