%YAML:1.0
# walking_static: three people walk through the view of a camera held almost still (a few mm
# and a fraction of a degree of hand-held shake), as in TUM fr3/walking_static.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: walking_static
description: "three people walking in front of an almost still camera (TUM walking_static)"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 2            # seed of every texture
camera_path:
  type: static               # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-1.6, 0.2, 1.25]  # camera centre (m)
  look_at: [3.0, -0.3, 0.9]    # the optical axis goes through this point
  jitter_m: 0.004            # amplitude of the shake (m)
  jitter_deg: 0.4            # amplitude of the shake (deg)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: crosses close to the camera, back and forth
  - kind: person             # person | box | pushed_box
    height_m: 1.80           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[0.0, -1.9], [0.0, 1.9]]   # [x, y] on the floor (m)
    speed_mps: 1.0           # walking speed (m/s)
    repeat: pingpong         # none | loop | pingpong
  # id 2: crosses further away the other way
  - kind: person
    height_m: 1.70
    motion: waypoints
    waypoints: [[1.4, 1.6], [1.4, -1.8]]
    speed_mps: 0.8
    repeat: pingpong
  # id 3: walks a loop towards the camera and back
  - kind: person
    height_m: 1.65
    motion: waypoints
    waypoints: [[2.0, 0.3], [0.7, -0.6], [-0.4, -0.2], [0.6, 0.8]]
    speed_mps: 0.7
    repeat: loop
    start_time_s: 0.5        # stands still until then (s)
