# The scene language: Flex scanner + Bison C++ parser (lalr1.cc, locations, reentrant
# scanner), generated at build time into the build tree, compiled into tomato_scene.
set(gen ${CMAKE_CURRENT_BINARY_DIR})
set(TOMATO_GRAMMAR_INCLUDE_DIR ${gen} ${CMAKE_CURRENT_SOURCE_DIR} PARENT_SCOPE)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene.y AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene.l)
  BISON_TARGET(SceneParser ${CMAKE_CURRENT_SOURCE_DIR}/scene.y ${gen}/scene_parser.cpp
    DEFINES_FILE ${gen}/scene_parser.hpp
    COMPILE_FLAGS "-Wall")
  FLEX_TARGET(SceneScanner ${CMAKE_CURRENT_SOURCE_DIR}/scene.l ${gen}/scene_scanner.cpp
    DEFINES_FILE ${gen}/scene_scanner.hpp)
  ADD_FLEX_BISON_DEPENDENCY(SceneScanner SceneParser)
  set(TOMATO_GRAMMAR_SOURCES ${BISON_SceneParser_OUTPUTS} ${FLEX_SceneScanner_OUTPUTS} PARENT_SCOPE)
endif()
