%YAML:1.0
# box_large: a still camera and a large textured box, close, that covers about 30 % of the view
# and drifts slowly across it (5 cm/s).
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: box_large
description: "still camera, a large textured box covering ~30 % of the view, moving slowly"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 9            # seed of every texture
camera_path:
  type: still                # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-2.0, 0.0, 0.45] # camera centre (m)
  look_at: [3.0, 0.0, 0.45]   # the optical axis goes through this point
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  - kind: box                # person | box | pushed_box
    class: box               # semantic class (one word)
    size: [0.6, 0.6, 0.9]    # extent along its own x (direction of motion), y, z (m)
    motion: crossing         # static | linear | waypoints | crossing
    distance_m: 1.55         # from the camera centre to the box centre (m)
    speed_mps: 0.05          # crossing speed (m/s)
    cross_time_s: -1         # on the optical axis at this time (s); -1 = middle of the sequence
    direction: left_to_right # left_to_right | right_to_left (in the image)
    elevation_m: 0.0         # height of its bottom above the floor (m)
