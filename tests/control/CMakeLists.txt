# Tests of the control module: kinematics, odometry, the follow controller, the simulated MBot,
# and closed-loop runs in simulated time (no LCM, no wall clock).
if(TARGET motionslam::control)
  motionslam_add_test(control diff_drive LABEL unit LIBS motionslam::control)
  motionslam_add_test(control follow_controller LABEL unit LIBS motionslam::control)
  motionslam_add_test(control mbot_sim LABEL unit LIBS motionslam::control)
  motionslam_add_test(control closed_loop LABEL unit LIBS motionslam::control)
  motionslam_add_test(control target_choice LABEL unit LIBS motionslam::control)
endif()
