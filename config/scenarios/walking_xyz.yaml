%YAML:1.0
# walking_xyz: two people walk in front of the camera while it moves along x, y and z, as in
# TUM fr3/walking_xyz. One crosses the view at about 1.6 m, one walks towards the camera and
# back; together they cover 10-40 % of the image.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: walking_xyz
description: "two people walking in front of a camera moving along x, y, z (TUM walking_xyz)"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 1            # seed of every texture
camera_path:
  type: xyz                  # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-1.6, 0.0, 1.3] # camera centre (m)
  look_at: [3.0, 0.0, 1.0]   # the optical axis goes through this point
  amplitude_m: [0.3, 0.15, 0.25]   # sinusoid amplitude along camera right, down, forward (m)
  period_s: [6.0, 7.5, 9.0]        # periods of the three sinusoids (s)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: crosses the view, turns at the side walls and crosses back
  - kind: person             # person | box | pushed_box
    height_m: 1.78           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[0.0, 0.8], [0.0, -1.9], [0.05, 1.9]]  # [x, y] on the floor (m)
    speed_mps: 0.9           # walking speed (m/s)
    repeat: loop             # none | loop | pingpong
  # id 2: walks towards the camera and back, slightly off-centre
  - kind: person
    height_m: 1.68
    motion: waypoints
    waypoints: [[2.3, -0.5], [0.4, -0.3], [-0.3, 0.4], [1.8, 0.9]]
    speed_mps: 0.8
    repeat: loop
    start_time_s: 0.0        # stands still until then (s)
