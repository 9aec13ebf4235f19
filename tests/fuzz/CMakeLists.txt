# libFuzzer targets for the file importers (scene JSON, robot JSON, trajectory
# CSV/YAML/KRL, URDF). Needs clang; tests/fuzz/run_fuzz.sh configures, builds and runs them.
# dal_core is instrumented for coverage when the configure adds -fsanitize=fuzzer-no-link
# to CMAKE_CXX_FLAGS (run_fuzz.sh does); the targets link the libFuzzer driver.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "DAL_BUILD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++-14); fuzz targets skipped")
  return()
endif()

foreach(name fuzz_scene fuzz_robot fuzz_trajectory fuzz_urdf)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE dal_core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# Seed writer for fuzz_trajectory (exporter output per format), used by run_fuzz.sh.
add_executable(make_trajectory_seeds make_trajectory_seeds.cpp)
target_link_libraries(make_trajectory_seeds PRIVATE dal_core)
