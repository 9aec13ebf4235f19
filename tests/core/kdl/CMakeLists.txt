# Cross-check of core/kinematics against Orocos KDL (Debian's liborocos-kdl-dev).
# Debian's KDL config defines no imported target: orocos_kdl_LIBRARIES is the plain
# library name orocos-kdl.
find_package(orocos_kdl REQUIRED)
dal_add_qtest(core ${CMAKE_CURRENT_SOURCE_DIR}/test_kdl_crosscheck.cpp)
target_include_directories(core_test_kdl_crosscheck PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(core_test_kdl_crosscheck PRIVATE ${orocos_kdl_LIBRARIES})

# The URDF importer against KDL built from the same file by kdl_parser (Debian's
# libkdl-parser-dev; its catkin config is not needed: the library and urdfdom suffice).
find_library(KDL_PARSER_LIBRARY kdl_parser)
if(KDL_PARSER_LIBRARY)
  dal_add_qtest(core ${CMAKE_CURRENT_SOURCE_DIR}/test_urdf_kdl.cpp)
  target_compile_definitions(core_test_urdf_kdl PRIVATE DAL_URDF_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../data/urdf")
  target_include_directories(core_test_urdf_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(core_test_urdf_kdl PRIVATE ${KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES})
else()
  message(WARNING "libkdl-parser-dev not found: the URDF/KDL cross-check is not built")
endif()
