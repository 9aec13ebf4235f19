# Headless scene tests: the built dualarm-lab run as a user runs it.
function(dal_add_app_test file)
  dal_add_qtest(scenes ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  get_filename_component(name ${file} NAME_WE)
  set(target scenes_${name})
  target_compile_definitions(${target} PRIVATE
    DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>"
    DAL_HEADLESS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/headless" ${ARGN})
  add_dependencies(${target} dualarm-lab)
  set_tests_properties(${target} PROPERTIES TIMEOUT 600)
endfunction()

dal_add_app_test(test_headless.cpp DAL_SCENES_DIR="${DAL_SCENES_DIR}")
target_link_libraries(scenes_test_headless PRIVATE Qt6::Gui)
# Scenes on imported URDF arms: run, export in every format, replay on the URDF.
dal_add_app_test(test_urdf_headless.cpp DAL_URDF_BAD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/urdf_bad")
# Each preset's note on its pseudo-inverse (issue 22), checked by running both readings.
dal_add_qtest(scenes ${CMAKE_CURRENT_SOURCE_DIR}/test_readings_presets.cpp)
set_tests_properties(scenes_test_readings_presets PROPERTIES TIMEOUT 600)
# The catalogue of quantities names the summary, the sweep, the compare table and the figures.
dal_add_app_test(test_catalogue.cpp DAL_SCENES_DIR="${DAL_SCENES_DIR}")
# Every checked claim ({{metric = value}}) of the presets' notes and the lessons, run and checked.
# Not under the sanitizers: its 74 full runs take 7 minutes there and exercise the code the
# scene tests already run under them (14 s in release).
if(NOT DAL_SANITIZE)
  dal_add_qtest(scenes ${CMAKE_CURRENT_SOURCE_DIR}/test_claims.cpp)
  target_compile_definitions(scenes_test_claims PRIVATE DAL_LESSONS_DIR="${DAL_LESSONS_DIR}")
  set_tests_properties(scenes_test_claims PROPERTIES TIMEOUT 600)
endif()
# Headless --exercise (issue 26): every lesson's exercises graded on their preset and solution.
# Not under the sanitizers either: its 50 full runs of the program passed 600 s there (33 s in
# release); the exercise parser and evaluator run under them in core_test_exercise.
if(NOT DAL_SANITIZE)
  dal_add_app_test(test_exercises.cpp DAL_SCENES_DIR="${DAL_SCENES_DIR}")
endif()
