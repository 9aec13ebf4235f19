# Headless scene tests: the built dualarm-lab run as a user runs it.
dal_add_qtest(scenes ${CMAKE_CURRENT_SOURCE_DIR}/test_headless.cpp)
target_link_libraries(scenes_test_headless PRIVATE Qt6::Gui)
target_compile_definitions(scenes_test_headless PRIVATE
  DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>"
  DAL_HEADLESS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/headless"
  DAL_SCENES_DIR="${DAL_SCENES_DIR}")
add_dependencies(scenes_test_headless dualarm-lab)
set_tests_properties(scenes_test_headless PROPERTIES TIMEOUT 600)

# Scenes on imported URDF arms: run, export in every format, replay on the URDF.
dal_add_qtest(scenes ${CMAKE_CURRENT_SOURCE_DIR}/test_urdf_headless.cpp)
target_compile_definitions(scenes_test_urdf_headless PRIVATE
  DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>"
  DAL_HEADLESS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/headless"
  DAL_URDF_BAD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/urdf_bad")
add_dependencies(scenes_test_urdf_headless dualarm-lab)
set_tests_properties(scenes_test_urdf_headless PROPERTIES TIMEOUT 600)
