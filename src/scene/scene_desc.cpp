#include "scene/scene_desc.h"

#include <cmath>
#include <filesystem>

namespace tomato {

int SceneDesc::frameCount() const {
    const double n = std::ceil(duration * fps - 1e-9);
    return n < 1 ? 1 : static_cast<int>(n);
}

std::string resolveScenePath(const SceneDesc& scene, const std::string& path) {
    namespace fs = std::filesystem;
    fs::path p(path);
    if (p.is_absolute() || scene.source_file.empty()) return p.lexically_normal().string();
    return (fs::path(scene.source_file).parent_path() / p).lexically_normal().string();
}

}  // namespace tomato
