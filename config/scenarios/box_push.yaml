%YAML:1.0
# box_push: a large static box (class chair, 0.9 m wide, 1.1 m high) stands 1.9 m in front of the
# camera, covering a fifth of the view; a person walks up to it and pushes it 2.2 m across the
# view to its right edge, then walks off into the room. The box is static for the first ~1.7 s: a
# class-based filter ("not a person, so static") fails on it once it moves. As hard for an
# unfiltered tracker as TUM's walking sequences (README, "Keypoint filters").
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
  # id 1: walks towards -y, reaches the box after ~1.7 s, pushes it across the view (until
  # ~5.3 s), then walks off into the room until the end
  - kind: person             # person | box | pushed_box
    height_m: 1.75           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[0.3, 2.4], [0.3, -0.8], [2.5, 1.1]]  # [x, y] on the floor (m)
    speed_mps: 0.6           # walking speed (m/s)
    repeat: none             # none | loop | pingpong
  # id 2: the box
  - kind: pushed_box
    class: chair             # semantic class (one word)
    size: [0.7, 0.9, 1.1]    # extent along its own x, y, z (m)
    motion: static           # a pushed box stands until it is pushed
    position: [0.3, 0.5, 0.0]  # centre of its bottom face (m)
    yaw_deg: 0.0             # heading (deg)
    pushed_by: 1             # id of the person who pushes it
    push_distance_m: 2.2     # how far it moves with the person (m)
    contact_m: 0.45          # the push starts when the person is this close to its footprint (m)
