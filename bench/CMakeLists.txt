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
