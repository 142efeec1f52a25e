motionslam_add_test(eval trajectory_eval LABEL unit LIBS motionslam::eval)
if(TARGET evaluate AND NOT MOTIONSLAM_UNIT_TESTS_ONLY)
  motionslam_add_test(eval evaluate_cli LABEL integration LIBS motionslam::eval)
  add_dependencies(test_eval_evaluate_cli evaluate)

  # evo agreement: evo (from the venv that scripts/setup_deps.sh makes in the build folder) and our
  # evaluate on the real trajectories in ../shared; exit code 77 (skipped) when either is absent,
  # 1 (failed) with CI=true.
  add_test(NAME eval/evo_agreement
    COMMAND ${CMAKE_COMMAND} -E env ${PROJECT_BINARY_DIR}/venv/bin/python3
            ${CMAKE_CURRENT_SOURCE_DIR}/evo_agreement.py --evaluate $<TARGET_FILE:evaluate>
            --data ${MOTIONSLAM_SHARED_DIR}/data/trajectories --out ${PROJECT_BINARY_DIR}/evo_agreement.json)
  set_tests_properties(eval/evo_agreement PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 600
    COST 100)
endif()
