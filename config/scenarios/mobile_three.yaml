%YAML:1.0
# mobile_three: a still camera and three textured boxes crossing its view at different
# distances, speeds and directions (mobile-object cost with three objects in view).
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: mobile_three
description: "still camera, three textured boxes crossing at 1.2, 2 and 3 m"
frames: 150                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
png_compression: 0           # fastest writes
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
  - kind: box
    class: suitcase
    size: [0.30, 0.20, 0.35]
    motion: crossing
    distance_m: 1.2
    speed_mps: 0.05
    direction: left_to_right
    elevation_m: 0.42
  - kind: box
    class: box
    size: [0.40, 0.30, 0.40]
    motion: crossing
    distance_m: 2.0
    speed_mps: 0.08
    direction: right_to_left
    elevation_m: 0.05
  - kind: box
    class: box
    size: [0.50, 0.40, 0.50]
    motion: crossing
    distance_m: 3.0
    speed_mps: 0.1
    direction: left_to_right
    elevation_m: 0.9
