%YAML:1.0
# Microsoft 7-Scenes (Kinect v1, nominal intrinsics of the dataset; colour and depth are not perfectly registered).
# Same keys as ORB-SLAM2's files; motionslam's own sections take their defaults.

Camera.fx: 585.0
Camera.fy: 585.0
Camera.cx: 320.0
Camera.cy: 240.0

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
# Raw depth units per metre (7-Scenes depth is in millimetres)
DepthMapFactor: 1000.0

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7

System.Deterministic: 0
