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

  # A custom command only gets a build rule in its own directory: tomato_scene (in
  # src/scene) depends on this target so the files exist before it compiles them.
  add_custom_target(tomato_grammar_sources
    DEPENDS ${BISON_SceneParser_OUTPUTS} ${FLEX_SceneScanner_OUTPUTS})
  # Once src/scene is configured: the dependency, and warnings off for the Flex output
  # only (its skeleton has unused functions and signed/unsigned comparisons).
  set_property(GLOBAL PROPERTY TOMATO_GRAMMAR_SCANNER_SOURCES ${FLEX_SceneScanner_OUTPUTS})
  function(tomato_grammar_attach)
    if(TARGET tomato_scene)
      get_property(scanner GLOBAL PROPERTY TOMATO_GRAMMAR_SCANNER_SOURCES)
      add_dependencies(tomato_scene tomato_grammar_sources)
      set_source_files_properties(${scanner}
        TARGET_DIRECTORY tomato_scene
        PROPERTIES COMPILE_OPTIONS "-w")
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL tomato_grammar_attach)
endif()
