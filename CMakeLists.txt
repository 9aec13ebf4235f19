cmake_minimum_required(VERSION 3.25)
project(DualArmLab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DAL_BUILD_GUI "Build the Qt GUI (widgets + app GUI mode)" ON)
option(DAL_BUILD_TESTS "Build the Qt Test suites" ON)
option(DAL_BUILD_BENCH "Build the Google Benchmark executable (tests/bench)" OFF)
option(DAL_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(DAL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# Never -march=native: Debian's prebuilt KDL is built without it and mixing
# Eigen alignment assumptions crashes (see design notes).
add_compile_options(-Wall -Wextra)
# GCC 12 reports -Wrestrict on plain `"," + std::string` inside libstdc++'s char_traits
# (GCC bug 105329, fixed in 13); every site it names is such a concatenation.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(DAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(box2d REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
# URDF import: urdfdom parses, Assimp reads mesh visuals (Debian liburdfdom-dev, libassimp-dev).
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
# Animated GIF clips of a run (core/io/gif_writer.h; Debian libgif-dev).
find_package(GIF REQUIRED)

set(DAL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(DAL_SCENES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set(DAL_ROBOTS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources/robots)
set(DAL_LESSONS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources/lessons)

# Install layout (bin/, share/dualarm-lab/). The program finds its data from its own
# location through the relative path bin -> data, so `cmake --install --prefix` and the
# package work under any prefix without rebuilding.
include(GNUInstallDirs)
set(DAL_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/dualarm-lab)
cmake_path(RELATIVE_PATH DAL_INSTALL_DATADIR BASE_DIRECTORY ${CMAKE_INSTALL_BINDIR} OUTPUT_VARIABLE DAL_DATA_REL)
# The AppStream component id; it also names the desktop entry and the icon, and the window
# gives it to the desktop (Wayland matches windows to menu entries by it). AppStream wants
# a reverse domain name: set the project's own domain here when it has one.
set(DAL_APP_ID "io.github.dualarmlab.DualArmLab" CACHE STRING "AppStream and desktop-entry id")

add_subdirectory(core)

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Svg Test)
if(DAL_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGL Charts)
endif()
# Always: dal_figures (headless figures) lives here; dal_widgets only with DAL_BUILD_GUI.
add_subdirectory(widgets)
add_subdirectory(app)

if(DAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(DAL_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/Install.cmake)
