motionslam_add_module(control
  SOURCES diff_drive.cc follow_controller.cc mbot_sim.cc target_choice.cc
  PUBLIC motionslam::core)
