# One GoogleTest executable per tests/test_<module>[_topic].cpp, registered with ctest.
# A test links only the library of its module (tomato_<module>) when there is one, so a
# module's tests build without the rest; test_cli and the like link the whole app.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_([a-z]+).*$" "\\1" module ${name})
  add_executable(${name} ${src})
  if(TARGET tomato_${module} AND NOT module STREQUAL "app")
    target_link_libraries(${name} PRIVATE tomato_${module})
  else()
    target_link_libraries(${name} PRIVATE tomato_app_lib)
    if(TARGET tomato)
      add_dependencies(${name} tomato)
      target_compile_definitions(${name} PRIVATE TOMATO_BINARY="$<TARGET_FILE:tomato>")
    endif()
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TOMATO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Where scripts/test.sh builds Pixie, which renders the RIB files (test_io_rib).
  target_compile_definitions(${name} PRIVATE TOMATO_PIXIE_DIR="${PROJECT_BINARY_DIR}/pixie")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

if(TOMATO_FUZZ)
  add_subdirectory(fuzz)
endif()

# The exact (rational) oracles of the CCD tests (exact_ccd_oracle.h, exact_edge_oracle.h):
# GMP's C++ interface.
foreach(oracle_test test_contact_ccd test_contact_edge_edge_ccd)
  if(TARGET ${oracle_test})
    find_path(GMPXX_INCLUDE_DIR gmpxx.h REQUIRED)
    find_library(GMPXX_LIBRARY gmpxx REQUIRED)
    find_library(GMP_LIBRARY gmp REQUIRED)
    target_include_directories(${oracle_test} PRIVATE ${GMPXX_INCLUDE_DIR})
    target_link_libraries(${oracle_test} PRIVATE ${GMPXX_LIBRARY} ${GMP_LIBRARY})
  endif()
endforeach()
