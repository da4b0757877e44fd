cmake_minimum_required(VERSION 3.25)
project(Tomato VERSION 0.1.0 LANGUAGES C CXX)

# Tomato: liquids interacting with thin deformable shells. See README.md and
# docs/ for the user side; docs/architecture.md for the architecture.

# The studio (ui/) is built by default when Qt 6 Widgets and OpenGLWidgets are there; the
# command line never links Qt, and src/ never includes it.
find_package(Qt6 6.2 QUIET COMPONENTS Widgets OpenGLWidgets)
if(Qt6_FOUND)
  set(tomato_studio_default ON)
else()
  set(tomato_studio_default OFF)
endif()
option(TOMATO_BUILD_STUDIO "Build the Qt studio tomato-studio (ui/)" ${tomato_studio_default})
if(NOT Qt6_FOUND AND NOT TOMATO_BUILD_STUDIO)
  message(STATUS "tomato-studio not built: Qt 6 Widgets/OpenGLWidgets not found "
                 "(scripts/install-deps.sh installs them)")
endif()
option(TOMATO_BUILD_BENCH "Build the Google Benchmark programs (bench/bench_*.cpp)" ON)
option(TOMATO_BUILD_TESTS "Build the GoogleTest suite (tests/)" ON)
option(TOMATO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(FLEX REQUIRED)
find_package(BISON 3.8 REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# Debian 12's SuiteSparse 5 ships no CMake or pkg-config files: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(Tomato::Cholmod INTERFACE IMPORTED)
target_include_directories(Tomato::Cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(Tomato::Cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

include(cmake/TomatoModule.cmake)
add_subdirectory(src/core)
add_subdirectory(src/cloth)
add_subdirectory(src/spatial)
add_subdirectory(src/fluid)
add_subdirectory(src/contact)
add_subdirectory(src/surface)
add_subdirectory(grammar)
add_subdirectory(src/scene)
add_subdirectory(src/io)
add_subdirectory(src/render)
# bench/: the harness library tomato_bench (`tomato bench`) always; its Google Benchmark
# programs only with TOMATO_BUILD_BENCH.
add_subdirectory(bench)
add_subdirectory(src/app)

if(TOMATO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TOMATO_BUILD_STUDIO)
  add_subdirectory(ui)
endif()
