# Cross-check of core/kinematics against Orocos KDL (Debian's liborocos-kdl-dev).
# Debian's KDL config defines no imported target: orocos_kdl_LIBRARIES is the plain
# library name orocos-kdl.
find_package(orocos_kdl REQUIRED)
dal_add_qtest(core ${CMAKE_CURRENT_SOURCE_DIR}/test_kdl_crosscheck.cpp)
target_include_directories(core_test_kdl_crosscheck PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(core_test_kdl_crosscheck PRIVATE ${orocos_kdl_LIBRARIES})
