# One folder per module; each folder's CMakeLists.txt calls motionslam_add_module().
# Order follows the dependency table of DESIGN.md (a module never reaches "up").
foreach(module core io eval sim feature map optim tracking mapping perception filter motion plane
        control loop system lcm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST MOTIONSLAM_SKIP_DIRS)
    add_subdirectory(${module})
  endif()
endforeach()
