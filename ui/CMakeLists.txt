# tomato-studio (docs/studio.md): the Qt 6 scene editor. Its logic (document, undo
# commands, simulation worker, picking, viewport) is the library tomato_studio_lib, which
# the program and ui/tests link; GL stays in src/render and the viewport widget.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGLWidgets)
set(CMAKE_AUTOMOC ON)

add_library(tomato_studio_lib STATIC
  main_window.cpp
  orbit_camera.cpp
  property_editor.cpp
  scene_document.cpp
  scene_properties.cpp
  simulation.cpp
  vertex_picking.cpp
  viewport_widget.cpp)
target_include_directories(tomato_studio_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tomato_studio_lib PUBLIC tomato_render tomato_io tomato_scene
                      Qt6::Widgets Qt6::OpenGLWidgets)
# Qt's `emit` macro would rewrite fluid::Emitter::emit: Q_EMIT, Q_SIGNALS instead.
target_compile_definitions(tomato_studio_lib PUBLIC QT_NO_KEYWORDS)

add_executable(tomato-studio main.cpp)
target_link_libraries(tomato-studio PRIVATE tomato_studio_lib)

if(TOMATO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
