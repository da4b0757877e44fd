# Off-screen OpenGL rendering (docs/rendering.md): the only module that includes GL.
# The GLSL sources of shaders/ are read into a generated .cpp at configure time, so the
# binary never looks for them at run time; editing a shader re-runs the configure step.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(PNG REQUIRED)

file(GLOB shader_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
     ${PROJECT_SOURCE_DIR}/shaders/*.frag)
list(SORT shader_files)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${shader_files})
set(shader_cpp "// Generated from shaders/ by src/render/CMakeLists.txt; do not edit.\n")
string(APPEND shader_cpp "#include \"render/shader_sources.h\"\nnamespace tomato::render {\n")
string(APPEND shader_cpp "const char* shaderSource(std::string_view name) {\n")
foreach(f ${shader_files})
  get_filename_component(n ${f} NAME)
  file(READ ${f} text)
  string(APPEND shader_cpp "    if (name == \"${n}\") return R\"tomato_glsl(${text})tomato_glsl\";\n")
endforeach()
string(APPEND shader_cpp "    return nullptr;\n}\n}  // namespace tomato::render\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp CONTENT "${shader_cpp}" @ONLY)

tomato_module(tomato_render DEPS tomato_scene PkgConfig::EPOXY PNG::PNG ${CMAKE_DL_LIBS}
              EXTRA_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
