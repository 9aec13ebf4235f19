# Qt-free core: Eigen kinematics and control, Box2D world, simulation, file formats.
file(GLOB_RECURSE DAL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dal_core STATIC ${DAL_CORE_SOURCES})
target_include_directories(dal_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dal_core PUBLIC Eigen3::Eigen box2d::box2d nlohmann_json::nlohmann_json yaml-cpp)
# urdfdom's config gives plain variables (its libraries plus console_bridge's).
target_include_directories(dal_core PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dal_core PRIVATE ${urdfdom_LIBRARIES} assimp::assimp GIF::GIF)
# The tests name the source tree's presets and robots directly (PUBLIC); the program looks
# its data up at run time (io/data_dirs.h), the source tree last (PRIVATE).
target_compile_definitions(dal_core PUBLIC
  DAL_SCENES_DIR="${DAL_SCENES_DIR}" DAL_ROBOTS_DIR="${DAL_ROBOTS_DIR}")
target_compile_definitions(dal_core PRIVATE
  DAL_SOURCE_SCENES_DIR="${DAL_SCENES_DIR}" DAL_SOURCE_ROBOTS_DIR="${DAL_ROBOTS_DIR}"
  DAL_SOURCE_LESSONS_DIR="${DAL_LESSONS_DIR}" DAL_DATA_REL="${DAL_DATA_REL}")
set_target_properties(dal_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
