# Scene description, parser (generated from grammar/), writer, validation, mesh import
# and the World builder.
tomato_module(tomato_scene
  DEPS tomato_cloth tomato_spatial tomato_fluid tomato_contact tomato_surface assimp::assimp
  EXTRA_SOURCES ${TOMATO_GRAMMAR_SOURCES})
target_include_directories(tomato_scene PUBLIC ${TOMATO_GRAMMAR_INCLUDE_DIR})
