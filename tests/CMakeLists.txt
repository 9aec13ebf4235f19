# Every tests/<suite>/test_*.cpp is one Qt Test executable and one CTest test.
set(CMAKE_AUTOMOC ON)
function(dal_add_qtest suite file)
  get_filename_component(name ${file} NAME_WE)
  set(target ${suite}_${name})
  add_executable(${target} ${file} ${ARGN})
  target_link_libraries(${target} PRIVATE dal_core Qt6::Core Qt6::Test)
  target_compile_definitions(${target} PRIVATE DAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS ${suite})
endfunction()

file(GLOB DAL_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cpp)
foreach(f ${DAL_CORE_TESTS})
  dal_add_qtest(core ${f})
endforeach()
# The soak checks that memory stays flat over a run. Under AddressSanitizer freed blocks wait in
# a quarantine (256 MB by default) before they are reused, so the resident size grows with what
# a run frees, not with what it keeps: a small quarantine there, so the check still means that
# (LeakSanitizer checks the leaks themselves).
if(DAL_SANITIZE)
  set_tests_properties(core_test_soak PROPERTIES
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:quarantine_size_mb=8")
endif()
# It decodes the clips it writes with giflib's reader.
target_link_libraries(core_test_gif_writer PRIVATE GIF::GIF)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/CMakeLists.txt)
  add_subdirectory(scenes)
endif()
if(DAL_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/widgets/CMakeLists.txt)
  add_subdirectory(widgets)
endif()
if(DAL_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_subdirectory(core/kdl)
endif()

# Every preset in scenes/ is a CTest test through the headless mode: it passes when the
# run meets the expectations written in the scene file (exit code 0).
file(GLOB DAL_PRESETS CONFIGURE_DEPENDS ${DAL_SCENES_DIR}/*.json)
foreach(scene ${DAL_PRESETS})
  get_filename_component(sname ${scene} NAME_WE)
  add_test(NAME scene_${sname}
           COMMAND dualarm-lab --headless ${scene} --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/scene_runs/${sname})
  set_tests_properties(scene_${sname} PROPERTIES LABELS scenes ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  # Each comparison the scene suggests (issue 15) is a test too: the scene and its variant
  # each meet their own expectations (--comparison N exits 0).
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene})
  file(READ ${scene} stext)
  string(JSON ncmp ERROR_VARIABLE nerr LENGTH "${stext}" comparisons)
  if(NOT nerr AND ncmp GREATER 0)
    math(EXPR last "${ncmp} - 1")
    foreach(k RANGE ${last})
      math(EXPR num "${k} + 1")
      add_test(NAME scene_${sname}_vs_${num}
               COMMAND dualarm-lab --headless ${scene} --quiet --comparison ${num}
                       --out ${CMAKE_CURRENT_BINARY_DIR}/scene_runs/${sname}_vs_${num})
      set_tests_properties(scene_${sname}_vs_${num} PROPERTIES LABELS scenes ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
    endforeach()
  endif()
endforeach()

# Issue 27: cmake --install, the installed program without a display, and the Debian package
# (tests/install/install_test.sh). Not for sanitizer builds, which are never shipped.
if(NOT DAL_SANITIZE)
  if(DAL_BUILD_GUI)
    set(dal_with_gui ON)
  else()
    set(dal_with_gui OFF)
  endif()
  add_test(NAME install_package
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_VERSION} ${DAL_APP_ID} ${CMAKE_COMMAND} ${CMAKE_CPACK_COMMAND}
                   ${CMAKE_SOURCE_DIR} ${dal_with_gui})
  set_tests_properties(install_package PROPERTIES LABELS install TIMEOUT 300)
endif()
