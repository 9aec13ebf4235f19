# Widget suites: real windows with GL scene views, so they run under Xvfb (Qt 6.4's
# offscreen platform cannot create GL contexts).
set(CMAKE_AUTOMOC ON)
find_program(DAL_XVFB_RUN xvfb-run)
function(dal_add_widget_test name)
  add_executable(widgets_${name} ${name}.cpp)
  target_link_libraries(widgets_${name} PRIVATE dal_widgets Qt6::Test)
  target_compile_definitions(widgets_${name} PRIVATE DAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
  if(DAL_XVFB_RUN)
    add_test(NAME widgets_${name}
             COMMAND ${DAL_XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:widgets_${name}>)
    # Keep the tests' autosaves out of the user's own recovery file.
    set_tests_properties(widgets_${name} PROPERTIES LABELS widgets TIMEOUT 600
                         ENVIRONMENT "DAL_RECOVERY_DIR=${CMAKE_CURRENT_BINARY_DIR}/recovery_${name}")
  endif()
endfunction()

dal_add_widget_test(test_mainwindow)
dal_add_widget_test(test_document)
dal_add_widget_test(test_supervisor_controls)

# Frame-time benchmark (prints figures, asserts none): 1280x800, every overlay on.
add_executable(widgets_bench_frames bench_frames.cpp)
target_link_libraries(widgets_bench_frames PRIVATE dal_widgets)
target_compile_definitions(widgets_bench_frames PRIVATE DAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data"
                           DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>")
dal_add_widget_test(test_recovery)
dal_add_widget_test(test_view3d)
dal_add_widget_test(test_gl_host)
dal_add_widget_test(test_classroom)
dal_add_widget_test(test_compare)
dal_add_widget_test(test_small_screen)
# GUI input soak: one minute in the test command; DAL_SOAK_SECONDS=3600 for the hour (README).
dal_add_widget_test(soak_gui)
dal_add_widget_test(test_teaching)
# Simulation > Sweep (issue 23), driven by input and checked against headless --sweep.
dal_add_widget_test(test_sweep)
target_compile_definitions(widgets_test_sweep PRIVATE DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>")
add_dependencies(widgets_test_sweep dualarm-lab)
# The Parameters dock: every field of every task type edited by typing, and undone.
dal_add_widget_test(test_parameters)
# Issue 24.2: every action that changes the document or the run leaves the views as a fresh window shows them.
dal_add_widget_test(test_fresh_views)
# Issue 24.5: every action that replaces the document asks about unsaved edits first.
dal_add_widget_test(test_nothing_lost)
# File > Export picture or clip (issue 24, point 6); it decodes the clips with giflib.
dal_add_widget_test(test_picture_export)
target_link_libraries(widgets_test_picture_export PRIVATE GIF::GIF)
# The Exercises dock (issue 26): every lesson's exercises solved by input, checked against --exercise.
dal_add_widget_test(test_exercises)
target_compile_definitions(widgets_test_exercises PRIVATE DAL_APP_PATH="$<TARGET_FILE:dualarm-lab>")
add_dependencies(widgets_test_exercises dualarm-lab)
# The Equations dock (issue 26): its numbers are the step's report, live and scrubbed.
dal_add_widget_test(test_equations)
# Issue 24.3: nothing elided or clipped at 1280x800 (labels, headers, legends, read-outs, scene labels).
dal_add_widget_test(test_nothing_cut)
# Presentation mode (issue 24.1) on a projector's 1920x1080 and on 1280x720: text sizes, overlaps,
# the fit and the way back, on the screen it runs on.
dal_add_widget_test(test_presentation)
if(DAL_XVFB_RUN)
  set_tests_properties(widgets_test_presentation PROPERTIES DISABLED TRUE)
  foreach(screen 1920x1080 1280x720)
    add_test(NAME widgets_test_presentation_${screen}
             COMMAND ${DAL_XVFB_RUN} -a -s "-screen 0 ${screen}x24" $<TARGET_FILE:widgets_test_presentation>)
    set_tests_properties(widgets_test_presentation_${screen} PROPERTIES LABELS widgets TIMEOUT 600
                         ENVIRONMENT "DAL_RECOVERY_DIR=${CMAKE_CURRENT_BINARY_DIR}/recovery_presentation_${screen}")
  endforeach()
endif()
# Issue 24.4: what the numbers mean (both redundancy counts, who raised a joint, the robot's
# ranges in the export dialog, lesson times as timeline links).
dal_add_widget_test(test_meaning)
