# The benchmark harness behind `tomato bench hash|sph|cloth` (harness/): a library the
# tool links, so it builds whenever the tool does and needs no Google Benchmark. It sees
# only the module libraries; headers are included as "harness/bench_<what>.h".
file(GLOB harness_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/harness/*.cpp)
add_library(tomato_bench STATIC ${harness_sources})
target_include_directories(tomato_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tomato_bench PUBLIC tomato_cloth tomato_spatial tomato_fluid tomato_contact tomato_render nlohmann_json::nlohmann_json)

if(NOT TOMATO_BUILD_BENCH)
  return()
endif()

# Benchmark programs: one per bench/bench_<module>[_topic].cpp (Google Benchmark),
# linking only its module's library where there is one (and the harness, for the
# headers it shares with `tomato bench`, such as plain_cloth_baseline.h).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^bench_([a-z]+).*$" "\\1" module ${name})
  add_executable(${name} ${src})
  if(TARGET tomato_${module})
    target_link_libraries(${name} PRIVATE tomato_${module} benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE tomato_bench benchmark::benchmark)
  endif()
endforeach()
# bench_cloth times the same plain loop as `tomato bench cloth` (harness/plain_cloth_baseline.h).
target_link_libraries(bench_cloth PRIVATE tomato_bench)

# Bullet soft-body comparison (bench_cloth_bullet.cpp, cloth engineer): Debian's
# libbullet-dev; its BulletConfig.cmake has relative paths, so link the plain names.
if(TARGET bench_cloth_bullet)
  find_path(BULLET_SOFTBODY_INCLUDE BulletSoftBody/btSoftBody.h PATH_SUFFIXES bullet)
  find_library(BULLET_SOFTBODY_LIBRARY BulletSoftBody)
  if(BULLET_SOFTBODY_INCLUDE AND BULLET_SOFTBODY_LIBRARY)
    target_include_directories(bench_cloth_bullet SYSTEM PRIVATE ${BULLET_SOFTBODY_INCLUDE})
    target_link_libraries(bench_cloth_bullet PRIVATE BulletSoftBody BulletDynamics BulletCollision LinearMath)
  else()
    message(STATUS "Bullet not found: bench_cloth_bullet is not built by default")
    set_target_properties(bench_cloth_bullet PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
endif()
