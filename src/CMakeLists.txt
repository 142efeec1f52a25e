# One folder per module; each folder's CMakeLists.txt calls motionslam_add_module().
# Order follows the dependency table of DESIGN.md (a module never reaches "up").
set(_modules core io eval sim feature map optim tracking mapping perception filter motion plane
    control loop system viewer lcm)
if(MOTIONSLAM_FUZZ)
  set(_modules core io feature map)  # what the readers and decoders of tests/fuzz need
endif()
foreach(module ${_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST MOTIONSLAM_SKIP_DIRS)
    add_subdirectory(${module})
  endif()
endforeach()
