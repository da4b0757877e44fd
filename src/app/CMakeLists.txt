# The `tomato` command-line tool. Commands live in tomato_app_lib so tests can call
# them in process as well as through the binary.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER app_sources EXCLUDE REGEX ".*/main\\.cpp$")
if(app_sources)
  add_library(tomato_app_lib STATIC ${app_sources})
  target_include_directories(tomato_app_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
else()
  add_library(tomato_app_lib INTERFACE)
endif()
# tomato_bench (bench/harness): the benchmarks behind `tomato bench`, wired in bench_command.cpp.
target_link_libraries(tomato_app_lib INTERFACE tomato_io tomato_render tomato_scene tomato_bench CLI11::CLI11)
if(app_sources)
  target_link_libraries(tomato_app_lib PUBLIC tomato_io tomato_render tomato_scene tomato_bench CLI11::CLI11)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(tomato main.cpp)
  target_link_libraries(tomato PRIVATE tomato_app_lib)
endif()
# `tomato study --plot` runs scripts/plot_study.py from the source tree.
if(app_sources)
  target_compile_definitions(tomato_app_lib PRIVATE TOMATO_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts")
endif()
