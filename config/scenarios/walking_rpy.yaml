%YAML:1.0
# walking_rpy: three people walk in front of a camera that rotates about its roll, pitch and yaw
# axes, as in TUM fr3/walking_rpy.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: walking_rpy
description: "three people walking in front of a camera rotating in roll, pitch, yaw (TUM walking_rpy)"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 3            # seed of every texture
camera_path:
  type: rpy                  # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-1.7, 0.0, 1.3] # camera centre (m)
  look_at: [3.0, 0.0, 1.0]   # the optical axis goes through this point (at zero angles)
  amplitude_deg: [12.0, 10.0, 20.0]  # roll (about the optical axis), pitch, yaw amplitudes (deg)
  period_s: [7.0, 8.0, 6.0]          # periods of the three sinusoids (s)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: crosses the view close to the camera, starting in view
  - kind: person             # person | box | pushed_box
    height_m: 1.76           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[-0.2, 0.5], [-0.2, -1.9], [-0.25, 1.9]]  # [x, y] on the floor (m)
    speed_mps: 0.9           # walking speed (m/s)
    repeat: loop             # none | loop | pingpong
  # id 2: walks towards the camera and back
  - kind: person
    height_m: 1.70
    motion: waypoints
    waypoints: [[0.9, -0.2], [-0.4, 0.3], [1.9, 0.9], [2.2, -0.6]]
    speed_mps: 0.8
    repeat: loop
  # id 3: crosses further away the other way
  - kind: person
    height_m: 1.66
    motion: waypoints
    waypoints: [[1.3, -1.0], [1.3, 1.9], [1.35, -1.9]]
    speed_mps: 0.7
    repeat: loop
