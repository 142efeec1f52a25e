%YAML:1.0
# kitchen_box_cross_far: one real frame of the 7-Scenes redkitchen repeated (a still camera: frame
# 264 of frames 0-299, the table in front, the counter and the shelves on the back wall behind
# it) and a textured box crossing the view at right angles, 2.5 m ahead, above the counter in
# front of the shelves (for mobile-object tests: speeds 0.01-1 m/s). 2.5 m is as far as this
# kitchen allows: at 3 m a box is behind its counters and walls in every view of both 7-Scenes
# segments (kitchen_box_cross is the same view with the box 1 m ahead). E.g.
#   make_sequence --scenario kitchen_box_cross_far --out DIR --set objects.0.speed_mps=0.05
# The scenario's world (background.*, include/motionslam/sim/scenario.h): x along the still
# camera's level viewing direction, y to its left, z up, floor at z = 0 (the camera 1.4 m above
# it); in this view the table fills x 0.8..1.4 m, y -0.6..0.6 m (top at z = 0.73 m), the
# counter x 2.1..2.4 m (top at about 0.9 m), the back wall 2.7..2.9 m.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: kitchen_box_cross_far
description: "7-Scenes kitchen frame repeated (still camera); a box crosses 2.5 m ahead at a set speed"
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
  # id 1: crosses the optical axis at mid-sequence, from left to right, above the counter
  - kind: box
    class: box               # semantic class (one word; no COCO class)
    size: [0.40, 0.30, 0.40] # extent along its own x (direction of motion), y, z (m)
    motion: crossing
    distance_m: 2.5          # from the camera centre, along its level optical axis (m)
    speed_mps: 0.1           # crossing speed (m/s)
    cross_time_s: -1         # on the optical axis at this time (s); -1 = middle of the sequence
    direction: left_to_right # left_to_right | right_to_left (in the image)
    elevation_m: 1.0         # its bottom above the floor (m): 0.1 m above the counter top
