# Qt-free core, one static library per layer, lowest first (issue 25). A layer links the
# layers below it and nothing above, and its files may include only headers of lower layers
# (math and kinematics share a rank and do not include each other): the check below runs
# at configure time and stops the build naming the file and the include that runs against
# the order. dal_core is all of them.
set(DAL_CORE_LAYERS model math kinematics world control sim io export)
set(DAL_RANK_model 0)
set(DAL_RANK_math 1)
set(DAL_RANK_kinematics 1)
set(DAL_RANK_world 2)
set(DAL_RANK_control 3)
set(DAL_RANK_sim 4)
set(DAL_RANK_io 5)
set(DAL_RANK_export 6)

foreach(layer IN LISTS DAL_CORE_LAYERS)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.h)
  foreach(f IN LISTS sources headers)
    file(STRINGS ${f} includes REGEX "^#include \"core/[a-z]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include \"core/([a-z]+)/.*" "\\1" used "${line}")
      if(NOT used STREQUAL layer AND NOT DAL_RANK_${used} LESS DAL_RANK_${layer})
        file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${f})
        message(FATAL_ERROR "${rel}: ${line} runs against the core layers "
                            "(${DAL_CORE_LAYERS}, lowest first): core/${layer} may include lower layers only")
      endif()
    endforeach()
  endforeach()
  add_library(dal_core_${layer} STATIC ${sources})
  target_include_directories(dal_core_${layer} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  set_target_properties(dal_core_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  foreach(lower IN LISTS DAL_CORE_LAYERS)
    if(DAL_RANK_${lower} LESS DAL_RANK_${layer})
      target_link_libraries(dal_core_${layer} PUBLIC dal_core_${lower})
    endif()
  endforeach()
endforeach()

target_link_libraries(dal_core_model PUBLIC Eigen3::Eigen)
target_link_libraries(dal_core_world PRIVATE box2d::box2d)
target_link_libraries(dal_core_io PUBLIC nlohmann_json::nlohmann_json yaml-cpp)
# urdfdom's config gives plain variables (its libraries plus console_bridge's).
target_include_directories(dal_core_io PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dal_core_io PRIVATE ${urdfdom_LIBRARIES} assimp::assimp GIF::GIF)
# The program looks its data up at run time (io/data_dirs.h), the source tree last.
target_compile_definitions(dal_core_io PRIVATE
  DAL_SOURCE_SCENES_DIR="${DAL_SCENES_DIR}" DAL_SOURCE_ROBOTS_DIR="${DAL_ROBOTS_DIR}"
  DAL_SOURCE_LESSONS_DIR="${DAL_LESSONS_DIR}" DAL_DATA_REL="${DAL_DATA_REL}")

add_library(dal_core INTERFACE)
target_link_libraries(dal_core INTERFACE dal_core_export)
# The tests name the source tree's presets and robots directly.
target_compile_definitions(dal_core INTERFACE DAL_SCENES_DIR="${DAL_SCENES_DIR}" DAL_ROBOTS_DIR="${DAL_ROBOTS_DIR}")
