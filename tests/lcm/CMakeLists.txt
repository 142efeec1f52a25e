# Tests of the lcm module: conversions, the node base (decoding, counters, mailbox), the follower
# and simulated-MBot nodes in-process over memq://, and one multi-process run inside a private
# network namespace (integration; skipped where unshare is not allowed).
if(TARGET motionslam::lcm)
  motionslam_add_test(lcm node LABEL unit LIBS motionslam::lcm)
  motionslam_add_test(lcm follower_node LABEL unit LIBS motionslam::lcm)
  motionslam_add_test(lcm mbot_sim_node LABEL unit LIBS motionslam::lcm)
  if(TARGET mbot_sim AND TARGET mbot_follower)
    motionslam_add_test(lcm multiprocess LABEL integration LIBS motionslam::core TIMEOUT 120)
    add_dependencies(test_lcm_multiprocess mbot_sim mbot_follower)
  endif()
endif()
