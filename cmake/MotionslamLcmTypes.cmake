# motionslam_lcm_types(<dir>): runs lcm-gen over <dir>/*.lcm at build time.
#  - C++ headers -> ${PROJECT_BINARY_DIR}/lcmtypes/include/<package>/*.hpp, in the INTERFACE target
#    motionslam::lcmtypes (installed with the headers);
#  - Java classes -> ${PROJECT_BINARY_DIR}/lcmtypes/motionslam_lcmtypes.jar for lcm-spy
#    (target motionslam_lcmtypes_jar, built when a JDK and lcm.jar are present).
function(motionslam_lcm_types dir)
  file(GLOB lcm_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.lcm)
  set(out ${PROJECT_BINARY_DIR}/lcmtypes)
  set(cpp_out ${out}/include)
  set(package motionslam_lcm)
  set(headers)
  foreach(f ${lcm_files})
    get_filename_component(base ${f} NAME_WE)
    list(APPEND headers ${cpp_out}/${package}/${base}.hpp)
  endforeach()
  add_custom_command(OUTPUT ${headers}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_out}
    COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${cpp_out} ${lcm_files}
    DEPENDS ${lcm_files}
    COMMENT "lcm-gen: C++ headers for ${dir}/*.lcm" VERBATIM)
  add_custom_target(motionslam_lcmtypes_cpp ALL DEPENDS ${headers})
  add_library(motionslam_lcmtypes INTERFACE)
  add_library(motionslam::lcmtypes ALIAS motionslam_lcmtypes)
  add_dependencies(motionslam_lcmtypes motionslam_lcmtypes_cpp)
  set_target_properties(motionslam_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
  target_include_directories(motionslam_lcmtypes INTERFACE
    $<BUILD_INTERFACE:${cpp_out}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS motionslam_lcmtypes EXPORT motionslamTargets)
  install(DIRECTORY ${cpp_out}/${package} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY MOTIONSLAM_MODULES motionslam_lcmtypes)

  if(Java_FOUND AND LCM_JAR)
    set(java_out ${out}/java)
    set(jar ${out}/motionslam_lcmtypes.jar)
    add_custom_command(OUTPUT ${jar}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${java_out}/classes
      COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${java_out}/src ${lcm_files}
      COMMAND ${CMAKE_COMMAND} -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCP=${LCM_JAR}
              -DSRC=${java_out}/src -DDST=${java_out}/classes -P ${PROJECT_SOURCE_DIR}/cmake/javac_all.cmake
      COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${java_out}/classes .
      DEPENDS ${lcm_files} ${PROJECT_SOURCE_DIR}/cmake/javac_all.cmake
      COMMENT "lcm-gen + javac: ${jar}" VERBATIM)
    add_custom_target(motionslam_lcmtypes_jar ALL DEPENDS ${jar})
    install(FILES ${jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
  else()
    message(WARNING "motionslam: no JDK or lcm.jar, the lcm-spy types jar is not built")
  endif()
endfunction()
