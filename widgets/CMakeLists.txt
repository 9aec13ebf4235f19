# dal_figures: QPainter figures of a run (PNG + SVG). Built always: the headless runner
# draws them on the offscreen platform, so it needs neither widgets nor OpenGL.
add_library(dal_figures STATIC figures/figures.cpp figures/figures.h figures/plot_engine.cpp figures/plot_engine.h
            figures/sweep_figure.cpp)
target_include_directories(dal_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dal_figures PUBLIC dal_core Qt6::Gui Qt6::Svg)

if(DAL_BUILD_GUI)
  set(CMAKE_AUTOMOC ON)
  set(CMAKE_AUTORCC ON)
  file(GLOB DAL_WIDGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  add_library(dal_widgets STATIC ${DAL_WIDGET_SOURCES})
  target_include_directories(dal_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(dal_widgets PUBLIC dal_core dal_figures Qt6::Widgets Qt6::OpenGL Qt6::Charts Qt6::Svg)
endif()
