# One folder per program, each a thin main() over library code.
file(GLOB app_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${app_dirs})
  get_filename_component(dir_name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir_name IN_LIST MOTIONSLAM_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
