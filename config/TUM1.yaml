%YAML:1.0
# TUM RGB-D Freiburg 1 sequences (published calibration of the fr1 Kinect).
# Same keys as ORB-SLAM2's TUM1.yaml; motionslam's own sections take their defaults.

Camera.fx: 517.306408
Camera.fy: 516.469215
Camera.cx: 318.643040
Camera.cy: 255.313989

Camera.k1: 0.262383
Camera.k2: -0.953104
Camera.p1: -0.005358
Camera.p2: 0.002628
Camera.k3: 1.163314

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
