# tomato-studio (docs/studio.md): the Qt 6 scene editor. Its logic (document, undo
# commands, simulation worker, picking, viewport) is the library tomato_studio_lib, which
# the program and ui/tests link; GL stays in src/render and the viewport widget.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGLWidgets)
# The live plots need Qt Charts (Debian: qt6-charts-dev); without it the studio is
# built without them.
find_package(Qt6 QUIET COMPONENTS Charts)
set(CMAKE_AUTOMOC ON)

add_library(tomato_studio_lib STATIC
  cloth_properties.cpp
  display_surface.cpp
  fluid_properties.cpp
  frame_export.cpp
  main_window.cpp
  main_window_objects.cpp
  obstacle_properties.cpp
  orbit_camera.cpp
  output_properties.cpp
  property_editor.cpp
  property_spec.cpp
  scene_document.cpp
  scene_objects.cpp
  scene_properties.cpp
  simulation.cpp
  vertex_picking.cpp
  view_properties.cpp
  viewport_widget.cpp)
target_include_directories(tomato_studio_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tomato_studio_lib PUBLIC tomato_render tomato_io tomato_scene
                      Qt6::Widgets Qt6::OpenGLWidgets)
if(TARGET Qt6::Charts)
  target_sources(tomato_studio_lib PRIVATE plot_panel.cpp)
  target_link_libraries(tomato_studio_lib PUBLIC Qt6::Charts)
  target_compile_definitions(tomato_studio_lib PUBLIC TOMATO_STUDIO_CHARTS)
  message(STATUS "tomato-studio: live plots with Qt Charts")
else()
  message(STATUS "tomato-studio: Qt6 Charts not found (Debian: qt6-charts-dev), no live plots")
endif()
# Qt's `emit` macro would rewrite fluid::Emitter::emit: Q_EMIT, Q_SIGNALS instead.
target_compile_definitions(tomato_studio_lib PUBLIC QT_NO_KEYWORDS)

add_executable(tomato-studio main.cpp)
target_link_libraries(tomato-studio PRIVATE tomato_studio_lib)

if(TOMATO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
