%YAML:1.0
# Synthetic sequences written by make_sequence (ideal pinhole, no distortion).
# Same keys as ORB-SLAM2's files; motionslam's own sections take their defaults.

Camera.fx: 525.0
Camera.fy: 525.0
Camera.cx: 319.5
Camera.cy: 239.5

Camera.k1: 0.0
Camera.k2: 0.0
Camera.p1: 0.0
Camera.p2: 0.0
Camera.k3: 0.0

Camera.width: 640
Camera.height: 480
Camera.fps: 30.0
# IR projector baseline (about 8 cm) times fx
Camera.bf: 40.0
# 0: BGR, 1: RGB (of images handed over through the API)
Camera.RGB: 1

# Close/far threshold in baselines
ThDepth: 40.0
# Raw depth units per metre
DepthMapFactor: 5000.0

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7

System.Deterministic: 0

# ---- Tracking and local mapping (docs/tracking/README.md; every key: src/core/settings_schema_tracking.cc) ----
Tracking.RefRatio: 0.75      # a keyframe below this x the reference keyframe's tracked points (mapper busy)
Tracking.RefRatioIdle: 0.9   # the same while the mapper is idle
Mapping.ModelledTime: 1      # deterministic runs: mapping takes the cost model's frame time (0: mapper always idle)
Mapping.ModelSpeed: 1        # this machine's speed against the cost model's reference machine

# ---- Keypoint filters and perception (docs/filters/README.md) ----
# none | semantic | bbox | bbox_reduction | flow_median | flow_rigid | epipolar | combined |
# oracle (synthetic ground truth); several, comma-separated, form a chain.
Filters.Type: "none"
Filters.BboxReduction.ThresholdPx: 2   # L1 distance to the object's segmented pixels (px)
Filters.FlowMedian.DeltaPx: 2.0        # allowed deviation from the median flow (px)
Filters.FlowRigid.ThresholdPx: 1.5     # |measured - rigid flow| above this + 3 sigma(depth) (px)
Filters.Epipolar.ThresholdPx: 1.0      # distance to the epipolar line (px)
Filters.Combined.DepthMarginM: 0.4     # combined: a geometric verdict alone in a person box counts
                                       # within this depth of the person (m)
Filters.Combined.OcclusionPx: 32       # combined: outside boxes, not within this of a nearer dynamic
                                       # keypoint (flow bleeding over an occlusion edge; px)
Filters.Floor.CellFraction: 0.25       # a filter never starves tracking: per cell of an 8x6 grid this
                                       # fraction stays static (marginal geometric verdicts taken back)
Filters.Floor.MarginalScore: 2         # marginal: residual below this x the test's threshold
Filters.Floor.MinStatic: 150           # and at least this many keypoints per frame stay static
Filters.Refill.MinFraction: 0.2        # a frame with at least this fraction of its keypoints dynamic gets
                                       # its ORB features again outside them (the whole budget; 0: off)
Filters.Refill.RadiusPx: 16            # no new feature this close to a dynamic keypoint (px)
# Models: relative paths resolve against Perception.ModelDir; the environment variable
# MOTIONSLAM_MODELS overrides it (e.g. MOTIONSLAM_MODELS=../shared/models).
Perception.ModelDir: "models"
Perception.Async: 1           # networks on their own thread, results carried by the flow (inline if deterministic)
Perception.MaxAgeS: 0.5       # a result inferred on an older frame than this is not used (s)
Perception.AsyncNice: 10      # the inference thread's nice value: tracking gets the CPU first
# none | darknet | onnx | file | sim
Perception.Detector.Type: "darknet"
Perception.Detector.Model: "yolo-fastest/yolo-fastest-1.1-xl.weights"
Perception.Detector.Config: "yolo-fastest/yolo-fastest-1.1-xl.cfg"
Perception.Detector.Classes: "yolo-fastest/coco.names"
Perception.Detector.InputSize: 320
Perception.Detector.Confidence: 0.3
Perception.Detector.DynamicClasses: ["person"]
# none | onnx | file | sim
Perception.Segmenter.Type: "onnx"
Perception.Segmenter.Model: "deeplabv3_mobilenetv2_voc/deeplabv3_mnv2_voc_257.onnx"
Perception.Segmenter.Classes: "deeplabv3_mobilenetv2_voc/labels.txt"
Perception.Segmenter.InputSize: 257
Perception.Segmenter.Mean: [127.5, 127.5, 127.5]   # x / 127.5 - 1
Perception.Segmenter.Scale: [0.00784313725490196]
Perception.Segmenter.DynamicClassIds: [15]         # VOC person
# none | dis_ultrafast | dis_fast | dis_medium | farneback | file
Perception.Flow.Type: "dis_ultrafast"

# ---- Mobile objects (docs/motion/README.md; every key: src/core/settings_schema_mobile.cc) ----
MobileObjects.Enabled: 1
# Candidate sources: rotation, position (tracking outliers), dynamic (filters), unmatched.
MobileObjects.Sources: "rotation,position,dynamic"
MobileObjects.DescriptorThreshold: 50    # Hamming distance: 50 low (strict), 100 high (lax)
MobileObjects.SeenWindow: 8              # interview: seen in MinSeen of the last SeenWindow frames
MobileObjects.MinSeen: 6
MobileObjects.SpeedSigmas: 5             # velocity significant against depth + pixel noise
MobileObjects.DepthSigma: [0.0012, 0.0019, 0.4]   # sigma(z) = a + b (z - c)^2 (m)
MobileObjects.DropAfter: 1.0             # an object unseen this long is dropped (s)
MobileObjects.EdgeGap: 0.1               # keypoints beyond a depth edge (gap > 0.1 z + 3 sqrt2 sigma) are no mobile points
MobileObjects.ReportSigmas: 4            # reported while moving this many sigmas against the static background
MobileObjects.RetireAfter: 0.5           # a reported object not moving this long is retired (s)

# ---- Loop closing and relocalisation (docs/loop/README.md; keys: src/core/settings_schema_loop.cc) ----
System.LoopClosing: 1        # 0: no loop closing (the keyframe database still serves relocalisation)
Loop.Vocabulary: ""          # ORB vocabulary; empty: orb_vocabulary.msv next to this file
Loop.Consistency: 3          # consecutive keyframes whose candidates agree on a place
Loop.MinKeyFrames: 10        # keyframes in the map, and since the last loop
Loop.RansacIterations: 300   # 3D-3D RANSAC of the loop verification
Loop.MinInliers: 20          # RANSAC inliers a candidate needs
Loop.MinMatches: 40          # pose inliers after the projection search
Loop.ConfirmKeyFrames: 2     # keyframes that must find the loop's points where its correction puts them
Loop.CovisibilityEdges: 100  # essential-graph covisibility weight
Loop.Database: "bow"         # "bow" (vocabulary) or "lsh" (FLANN LSH voting; not deterministic)
Loop.GlobalBA: 0             # 1: global bundle adjustment after each loop's pose graph (own thread)
Loop.GlobalBAIterations: 10  # iterations of each of its two passes

# ---- Planes of the map (docs/planes/README.md; every key: src/core/settings_schema_planes.cc) ----
Planes.Enabled: 1                  # segment the map after map updates (own thread; in order if deterministic)
Planes.EveryKeyFrames: 1           # after every N-th keyframe local mapping processed
Planes.MinInterval: 0              # and at least this much sequence time apart (s)
Planes.UpHint: [0, -1, 0]          # map = first camera frame of a roughly level camera: up is about -y
Planes.StaticLabels: "ground,wall,horizontal"   # planes the mobile-object tracker treats as static
Planes.MobileExclusion: "ids"      # none | ids (their map points) | planes (also the plane equations)
