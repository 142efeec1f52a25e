%YAML:1.0
# walking_halfsphere: two people walk in front of a camera that moves over a half sphere of
# 0.6 m radius while looking at the scene centre, as in TUM fr3/walking_halfsphere.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: walking_halfsphere
description: "two people walking in front of a camera moving on a half sphere (TUM walking_halfsphere)"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 4            # seed of every texture
camera_path:
  type: halfsphere           # still|static|xyz|rpy|halfsphere|loop|robot|follow
  position: [-1.5, 0.0, 1.3] # camera centre at zero sweep (m); the sphere's front point
  look_at: [2.0, 0.0, 1.0]   # the camera always looks at this point
  radius_m: 0.6              # sphere radius (m)
  sweep_deg: [50.0, 30.0]    # azimuth and elevation amplitudes on the sphere (deg)
  sweep_period_s: [12.0, 8.0]  # periods of the azimuth and elevation sinusoids (s)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects:
  # id 1: crosses the view, turns at the side walls and crosses back
  - kind: person             # person | box | pushed_box
    height_m: 1.74           # person height (m)
    motion: waypoints        # static | linear | waypoints | crossing
    waypoints: [[0.2, -0.6], [0.2, 1.9], [0.25, -1.9]]  # [x, y] on the floor (m)
    speed_mps: 0.8           # walking speed (m/s)
    repeat: loop             # none | loop | pingpong
  # id 2: walks towards the camera and back
  - kind: person
    height_m: 1.82
    motion: waypoints
    waypoints: [[2.1, -0.4], [0.2, 0.1], [-0.4, 0.5], [1.5, 1.0]]
    speed_mps: 0.7
    repeat: loop
