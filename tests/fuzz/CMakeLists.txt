# libFuzzer targets (configure with -DTOMATO_FUZZ=ON and CC=clang CXX=clang++; see
# scripts/fuzz.sh). The scene-parser target compiles the parser's own sources with the
# sanitizers rather than linking tomato_scene, so it needs none of the solver modules:
# what it exercises (grammar, parser, validation, writer) is all instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TOMATO_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
endif()
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
add_executable(fuzz_scene_parser
  fuzz_scene_parser.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_parser.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_parse_context.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_confinement.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_validation.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_writer.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_keywords.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_desc.cpp
  ${PROJECT_SOURCE_DIR}/src/cloth/cloth_settings.cpp
  ${PROJECT_SOURCE_DIR}/src/fluid/fluid_settings.cpp
  ${PROJECT_SOURCE_DIR}/src/core/error.cpp
  ${TOMATO_GRAMMAR_SOURCES})
add_dependencies(fuzz_scene_parser tomato_grammar_sources)
set_source_files_properties(${TOMATO_GRAMMAR_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(fuzz_scene_parser PRIVATE ${PROJECT_SOURCE_DIR}/src ${TOMATO_GRAMMAR_INCLUDE_DIR})
target_link_libraries(fuzz_scene_parser PRIVATE Eigen3::Eigen)
target_compile_options(fuzz_scene_parser PRIVATE ${fuzz_flags})
target_link_options(fuzz_scene_parser PRIVATE ${fuzz_flags})
