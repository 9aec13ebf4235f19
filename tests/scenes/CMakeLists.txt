# Headless scene tests: the built dualarm-lab run as a user runs it.
dal_add_qtest(scenes ${CMAKE_CURRENT_SOURCE_DIR}/test_headless.cpp)
target_link_libraries(scenes_test_headless PRIVATE Qt6::Gui)
target_compile_definitions(scenes_test_headless PRIVATE
  DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>"
  DAL_HEADLESS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/headless"
  DAL_SCENES_DIR="${DAL_SCENES_DIR}")
add_dependencies(scenes_test_headless dualarm-lab)
set_tests_properties(scenes_test_headless PROPERTIES TIMEOUT 600)
