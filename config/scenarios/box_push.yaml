%YAML:1.0
# box_push: a static chair-sized box stands in front of the camera; a person walks up to it and
# pushes it 1.5 m across the view, then walks away. The box is static for the first ~2 s: a
# class-based filter ("not a person, so static") fails on it once it moves.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: box_push
description: "a person walks to a static box (class chair) and pushes it across the view"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 5            # seed of every texture
camera_path:
  type: static               # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-1.6, 0.0, 1.3] # camera centre (m)
  look_at: [2.0, -0.2, 0.7]  # the optical axis goes through this point
  jitter_m: 0.002            # amplitude of the shake (m)
  jitter_deg: 0.2            # amplitude of the shake (deg)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: walks towards -y, reaches the box after ~2 s, pushes it to the corner, walks off
  - kind: person             # person | box | pushed_box
    height_m: 1.75           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[0.9, 2.1], [0.9, -0.6], [2.3, -0.9]]  # [x, y] on the floor (m)
    speed_mps: 0.6           # walking speed (m/s)
    repeat: none             # none | loop | pingpong
  # id 2: the box
  - kind: pushed_box
    class: chair             # semantic class (one word)
    size: [0.5, 0.5, 0.9]    # extent along its own x, y, z (m)
    motion: static           # a pushed box stands until it is pushed
    position: [0.9, 0.3, 0.0]  # centre of its bottom face (m)
    yaw_deg: 0.0             # heading (deg)
    pushed_by: 1             # id of the person who pushes it
    push_distance_m: 1.5     # how far it moves with the person (m)
    contact_m: 0.45          # the push starts when the person is this close to its footprint (m)
