%YAML:1.0
# static_room: the furnished room with nothing moving; the camera moves along x, y and z as in
# TUM fr3/walking_xyz. The baseline for tracking accuracy without dynamics.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: static_room
description: "furnished room, no moving objects, xyz camera motion"
frames: 300                 # number of frames [1, 100000]
fps: 30                     # frame rate [1, 120]
seed: 0                     # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]     # x y z extent (m); the room is centred on x = y = 0, floor z = 0
  furniture: standard       # standard | none
  texture_seed: 1           # seed of every texture
camera_path:
  type: xyz                 # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-1.6, 0.0, 1.3]   # camera centre (m)
  look_at: [3.0, 0.0, 1.0]     # the optical axis goes through this point
  amplitude_m: [0.3, 0.15, 0.25]   # sinusoid amplitude along camera right, down, forward (m)
  period_s: [6.0, 7.5, 9.0]        # periods of the three sinusoids (s)
sensor:
  depth_noise: 1.0          # scale of the Kinect sigma(z); 0 = exact depth
  depth_max_m: 5.0          # no reading beyond (m)
  edge_dropout: 0.3         # probability of no reading at a depth discontinuity
objects: []
