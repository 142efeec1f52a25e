%YAML:1.0
# TUM RGB-D Freiburg 3 sequences (fr3 images are already undistorted; walking_*, sitting_* are here).
# Same keys as ORB-SLAM2's TUM3.yaml; motionslam's own sections take their defaults.

Camera.fx: 535.4
Camera.fy: 539.2
Camera.cx: 320.1
Camera.cy: 247.6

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
