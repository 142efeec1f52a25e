%YAML:1.0
# loop: the camera goes once round the room on an ellipse, looking out at the walls, and comes
# back to its start pose at the last frame, re-viewing where it began (for loop closing).
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: loop
description: "camera goes once round the room looking at the walls and returns to its start"
frames: 901                  # one lap of 30 s at 30 fps, plus the frame back at the start
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
room:
  size: [6.0, 5.0, 2.8]      # x y z extent (m); centred on x = y = 0, floor at z = 0
  furniture: standard        # standard | none
  texture_seed: 6            # seed of every texture
camera_path:
  type: loop                 # still|static|xyz|rpy|halfsphere|loop|robot|follow
  center: [0.0, 0.0]         # centre of the ellipse (m)
  radii_m: [1.0, 0.8]        # half axes along x and y (m)
  height_m: 1.3              # camera height (m)
  lap_s: 30.0                # time for one lap (s); the path is back at its start after lap_s
  phase_deg: 180.0           # angle on the ellipse at t = 0 (deg)
  pitch_deg: -8.0            # + looks up (deg)
  look: outward              # outward | inward | forward
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z); 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at a depth discontinuity
objects: []
