# motionslam_add_module(<name> SOURCES ... [PUBLIC ...] [PRIVATE ...])
# One static library per module: target motionslam_<name>, alias motionslam::<name>, installed and
# exported as motionslam::<name>; public headers live in include/motionslam/<name>/.
set(MOTIONSLAM_WARNINGS -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  list(APPEND MOTIONSLAM_WARNINGS -Wshadow-uncaptured-local)  # the fuzzing build
else()
  list(APPEND MOTIONSLAM_WARNINGS -Wshadow=local)
endif()

# Sanitizer build (scripts/test.sh --sanitize). Checks stay recoverable so that
# scripts/ubsan.supp can silence known bugs inside third-party headers; UBSAN_OPTIONS sets
# halt_on_error=1, so every other report still fails the test. -fno-sanitize=vptr: the vptr check
# crashes LCM 1.3.1's C++ wrapper (lcm-cpp-impl.hpp callbacks get a user_data pointer that the
# check cannot type), while the same code is clean under valgrind and under ASan without it.
# -fno-sanitize=alignment,null: these two checks instrument every Eigen expression and made a
# translation unit 2-4x slower to compile (se3.cc: 41 s -> 10 s at -O1 -g1). ASan still reports a
# null dereference (SEGV on address 0 with a stack trace), and a misaligned Eigen access is caught
# by Eigen's own assertion in Debug builds.
set(MOTIONSLAM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize=vptr,alignment,null
    -fno-omit-frame-pointer)

# ThreadSanitizer build (scripts/test.sh --tsan): data races and lock-order inversions in our
# threads (local mapping, loop closing, planes, the LCM nodes' workers); third-party libraries are
# not instrumented (their own synchronisation is invisible to it, their data accesses too).
set(MOTIONSLAM_TSAN_FLAGS -fsanitize=thread -fno-omit-frame-pointer)

# Fuzzing build (scripts/fuzz.sh, Clang): coverage instrumentation for libFuzzer and the same
# sanitizers, every report fatal (a fuzzer stops at the first one and keeps the input).
set(MOTIONSLAM_FUZZ_FLAGS -fsanitize=fuzzer-no-link ${MOTIONSLAM_SANITIZER_FLAGS}
    -fno-sanitize-recover=all)

function(motionslam_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target motionslam_${name})
  add_library(${target} ${M_SOURCES})
  add_library(motionslam::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME motionslam_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  target_compile_options(${target} PRIVATE ${MOTIONSLAM_WARNINGS})
  if(MOTIONSLAM_SANITIZE)
    # PUBLIC: everything that links a module (tests, apps) is instrumented too.
    target_compile_options(${target} PUBLIC ${MOTIONSLAM_SANITIZER_FLAGS})
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(MOTIONSLAM_FUZZ)
    target_compile_options(${target} PUBLIC ${MOTIONSLAM_FUZZ_FLAGS})
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(MOTIONSLAM_SANITIZE_THREAD)
    target_compile_options(${target} PUBLIC ${MOTIONSLAM_TSAN_FLAGS})
    target_link_options(${target} PUBLIC -fsanitize=thread)
  endif()
  install(TARGETS ${target} EXPORT motionslamTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY MOTIONSLAM_MODULES ${target})
endfunction()

# motionslam_add_app(<name> SOURCES ... LIBS ...): a program in apps/<name>/, installed to bin/.
function(motionslam_add_app name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
  target_compile_options(${name} PRIVATE ${MOTIONSLAM_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
