%YAML:1.0
# TUM RGB-D Freiburg 2 sequences (published calibration of the fr2 Kinect).
# Same keys as ORB-SLAM2's TUM2.yaml; motionslam's own sections take their defaults.

Camera.fx: 520.908620
Camera.fy: 521.007327
Camera.cx: 325.141442
Camera.cy: 249.701764

Camera.k1: 0.231222
Camera.k2: -0.784899
Camera.p1: -0.003257
Camera.p2: -0.000105
Camera.k3: 0.917205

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
DepthMapFactor: 5208.0

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7

System.Deterministic: 0
