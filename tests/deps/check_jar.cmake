# The lcm-spy jar holds a class for every message type.
execute_process(COMMAND ${JAR} tf ${FILE} OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cannot list ${FILE}")
endif()
foreach(type rgbd_frame_t slam_pose_t map_points_t planes_t plane_t mobile_objects_t mobile_object_t
             follow_target_t mbot_motor_command_t odometry_t mbot_encoder_t)
  string(FIND "${listing}" "motionslam_lcm/${type}.class" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${FILE} has no motionslam_lcm/${type}.class")
  endif()
endforeach()
