# The benchmark harness behind `tomato bench hash|sph|cloth` (harness/): a library the
# tool links, so it builds whenever the tool does and needs no Google Benchmark. It sees
# only the module libraries; headers are included as "harness/bench_<what>.h".
file(GLOB harness_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/harness/*.cpp)
add_library(tomato_bench STATIC ${harness_sources})
target_include_directories(tomato_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The cloth rows of `bench contact` read the sample scenes' table mesh (scenes/meshes/).
target_compile_definitions(tomato_bench PRIVATE TOMATO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tomato_bench PUBLIC tomato_cloth tomato_spatial tomato_fluid tomato_contact tomato_surface tomato_render nlohmann_json::nlohmann_json)
# OpenVDB (libopenvdb-dev), the peer of `tomato bench surface`: linked here only, and
# optional (the bench leaves its runs out without it).
# Found by hand: Debian's FindOpenVDB.cmake also wants Boost components the bench does
# not use.
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OPENVDB_LIBRARY openvdb)
find_library(TBB_LIBRARY tbb)
find_library(IMATH_LIBRARY NAMES Imath Imath-3_1)
if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY AND TBB_LIBRARY AND IMATH_LIBRARY)
  target_include_directories(tomato_bench SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(tomato_bench PRIVATE ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
  target_compile_definitions(tomato_bench PRIVATE TOMATO_HAVE_OPENVDB)
else()
  message(STATUS "OpenVDB not found: tomato bench surface runs without its OpenVDB peer")
endif()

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
