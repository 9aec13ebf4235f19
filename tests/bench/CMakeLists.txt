# dal_bench: Google Benchmark timings of the control loop against Orocos KDL (same binary,
# same inputs). Debian's KDL config has no imported target: orocos_kdl_LIBRARIES is the
# plain library name orocos-kdl.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
add_executable(dal_bench bench_control.cpp)
target_include_directories(dal_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(dal_bench PRIVATE dal_core benchmark::benchmark ${orocos_kdl_LIBRARIES})
