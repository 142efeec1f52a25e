%YAML:1.0
# robot_follow: the camera of a small ground robot (0.2 m above the floor, planar motion,
# looking forward) follows a person who walks round the room, 1.5 m behind.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: robot_follow
description: "ground-robot camera (0.2 m high, planar) following a walking person"
frames: 600                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 7            # seed of every texture
camera_path:
  type: follow               # still|static|xyz|rpy|halfsphere|loop|robot|follow
  target: 1                  # id of the person to follow (must walk on waypoints)
  distance_m: 1.5            # distance behind the person along the person's path (m)
  height_m: 0.2              # camera height above the floor (m)
  pitch_deg: 10.0            # + looks up (deg); constant, so the motion stays planar
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: walks round the room; the robot starts 1.5 m behind the first waypoint
  - kind: person             # person | box | pushed_box
    height_m: 1.75           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[1.5, 0.3], [1.5, -1.2], [-1.5, -1.2], [-1.5, 1.2], [1.5, 1.2]]  # [x, y] (m)
    speed_mps: 0.5           # walking speed (m/s)
    repeat: loop             # none | loop | pingpong
