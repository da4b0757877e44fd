# Benchmark programs: one per bench/bench_<module>[_topic].cpp (Google Benchmark),
# linking only its module's library where there is one.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^bench_([a-z]+).*$" "\\1" module ${name})
  add_executable(${name} ${src})
  if(TARGET tomato_${module})
    target_link_libraries(${name} PRIVATE tomato_${module} benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE tomato_app_lib benchmark::benchmark)
  endif()
endforeach()
