%YAML:1.0
# kitchen_walking_still: one real frame of the 7-Scenes redkitchen repeated (a still camera:
# frame 264 of frames 0-299, as in kitchen_box_cross), like TUM fr3/walking_static, and a real
# person cut out of TUM fr3/walking_xyz walking back and forth across the view between the table
# and the counter, 1.8 m ahead.
# The scenario's world (background.*, include/motionslam/sim/scenario.h): x along the still
# camera's level viewing direction, y to its left, z up, floor at z = 0 (the camera 1.4 m above
# it); in this view the table fills x 0.8..1.4 m, y -0.6..0.6 m (top at z = 0.73 m), the free
# floor x 1.6..2.0 m, the counter x 2.1..2.4 m, the back wall 2.7..2.9 m.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: kitchen_walking_still
description: "7-Scenes kitchen frame repeated (still camera); a real cut-out person walks across"
frames: 300                  # number of frames [1, 100000]
fps: 30                      # frame rate [1, 120]
seed: 0                      # seed of all noise [0, 2147483647]
background:
  sequence: ../../../shared/data/sevenscenes_redkitchen  # from this file's folder
  still_frame: 264           # this frame for every output frame (a still camera)
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z) on object pixels; 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at an object's depth edges
objects:
  # id 1: the man standing on the right of TUM fr3/walking_xyz 1341846313.592026 (head to
  # mid-thigh, 1.22 m of him), his real colour and depth relief, walking across 1.8 m ahead
  # from left to right and back; his cut-off lower edge floats 0.5 m above the floor, below the
  # table's edge in this view
  - kind: cutout
    cutout:
      image: ../../../shared/data/tum_walking_xyz_2frames/rgb/1341846313.592026.png
      depth: ../../../shared/data/tum_walking_xyz_2frames/depth/1341846313.592088.png
      mask: ../../../shared/data/tum_walking_xyz_2frames/mask/1341846313.592026.png
      component: 0           # the largest person region of the mask: the standing man
    motion: waypoints
    waypoints: [[1.8, 0.9], [1.8, -0.9]]  # [x, y] on the floor (m)
    speed_mps: 0.5           # walking speed (m/s)
    repeat: pingpong
    elevation_m: 0.5         # his lower edge above the floor (m)
