# tomato_module(<name> [DEPS targets...] [EXTRA_SOURCES files...])
# One library per folder of src/ (docs/architecture.md "Modules"), from every .cpp in the folder.
# A folder with no sources yet (a later issue's module) is an INTERFACE target so the
# dependency graph is in place from the start.
function(tomato_module name)
  cmake_parse_arguments(TM "" "" "DEPS;EXTRA_SOURCES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(APPEND sources ${TM_EXTRA_SOURCES})
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${name} PUBLIC ${TM_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${name} INTERFACE ${TM_DEPS})
  endif()
endfunction()
