%YAML:1.0
# kitchen_box_push: the real 7-Scenes redkitchen (frames 0-299) with the real moving camera (its
# ground truth is the camera path) and a textured box (class box, no COCO class) standing on the
# kitchen table. An articulated person waits at the counter corner, walks to the far side of the
# table from 2.7 s, reaches the box at 6.7 s and pushes it 0.9 m across the table top until
# 9.7 s (frames 201-291, all in view; the camera looks away from the box in frames 118-144).
# The box stands still, in view, for the first 200 frames: a class-based filter cannot see it
# move, only geometric tests can.
# The scenario's world (background.*, include/motionslam/sim/scenario.h): x along the cameras'
# mean level viewing direction, y to its left, z up, floor at z = 0 below the mean camera
# centre (about 1.4 m above the floor); the table fills x 0.4..1.4 m, y -1.3..0.0 m, its top at
# z = 0.73 m; the box starts at x = 1.0 m, y = -0.15 m, 0.25 m from the table's far edge.
# Keys and ranges: include/motionslam/sim/scenario.h (make_sequence --help).
name: kitchen_box_push
description: "7-Scenes kitchen 0-299, real moving camera; a person pushes a box across the table"
frames: 300                  # number of frames [1, 300 - background.first]
seed: 0                      # seed of all noise [0, 2147483647]
background:
  sequence: ../../../shared/data/sevenscenes_redkitchen  # from this file's folder
  first: 0                   # first background frame
sensor:
  depth_noise: 1.0           # scale of the Kinect sigma(z) on object pixels; 0 = exact depth
  edge_dropout: 0.3          # probability of no reading at an object's depth edges
objects:
  # id 1: waits at the counter corner until 2.7 s, walks behind the table (which hides the
  # legs), pushes the box from 6.7 s to 9.7 s, then walks on
  - kind: person
    height_m: 1.75
    motion: waypoints
    waypoints: [[2.0, 1.3], [1.45, 0.6], [1.45, -1.8]]  # [x, y] on the floor (m)
    speed_mps: 0.3           # walking speed (m/s)
    repeat: none
    start_time_s: 2.7        # stands at the first waypoint until then (s)
  # id 2: the box on the table top
  - kind: pushed_box
    class: box               # semantic class (one word; no COCO class)
    size: [0.4, 0.4, 0.45]   # extent along its own x, y, z (m)
    motion: static
    position: [1.0, -0.15, 0.74]  # centre of its bottom face (m): on the table top
    yaw_deg: 0.0
    pushed_by: 1             # id of the person who pushes it
    push_distance_m: 0.9     # how far it moves with the person (m)
    contact_m: 0.35          # the push starts when the person is this close to its footprint (m)
