%YAML:1.0
# box_cross: a still camera and one textured box that crosses its view at right angles, at a set
# distance and speed (for mobile-object tests: speeds 0.01-1 m/s at 1 m or 3 m), e.g.
#   make_sequence --scenario box_cross --out DIR --set objects.0.speed_mps=0.05 \
#                 --set objects.0.distance_m=3
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: box_cross
description: "still camera, one textured box crossing the view at a set speed and distance"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 8            # seed of every texture
camera_path:
  type: still                # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-2.0, 0.0, 0.6] # camera centre (m)
  look_at: [3.0, 0.0, 0.6]   # the optical axis goes through this point
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: crosses the optical axis at mid-sequence
  - kind: box                # person | box | pushed_box
    class: suitcase          # semantic class (one word)
    size: [0.30, 0.20, 0.35] # extent along its own x (direction of motion), y, z (m)
    motion: crossing         # static | linear | waypoints | crossing
    distance_m: 1.0          # from the camera centre, along its (horizontal) optical axis (m)
    speed_mps: 0.1           # crossing speed (m/s)
    cross_time_s: -1         # on the optical axis at this time (s); -1 = middle of the sequence
    direction: left_to_right # left_to_right | right_to_left (in the image)
    elevation_m: 0.42        # height of its bottom above the floor (m): at the camera's height
