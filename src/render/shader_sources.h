#pragma once
// The GLSL sources of shaders/, built into the binary (src/render/CMakeLists.txt).
#include <string_view>

namespace tomato::render {

// The text of shaders/<name> (e.g. "mesh.vert"), or null when there is no such file.
const char* shaderSource(std::string_view name);

}  // namespace tomato::render
