#include "scene/scene_keywords.h"

#include <algorithm>

namespace tomato {

const std::vector<KeywordBlock>& sceneKeywordBlocks() {
    static const std::vector<KeywordBlock> blocks = {
        {"file", {"scene", "include"}},
        {"scene",
         {"duration", "fps", "gravity", "cloth", "fluid", "obstacle", "camera", "light", "output"}},
        {"cloth",
         {"grid",         "size",     "center",         "mesh",    "scale",    "translate",
          "mass",         "stretch",  "shear",          "bend",    "damping",  "air_friction",
          "wind",         "pin",      "integrator",     "dt",      "filter",   "solver",
          "tol",          "max_iter", "on_instability", "texture", "friction", "thickness",
          "self_contact", "maps"}},
        {"fluid",
         {"block",
          "sphere",
          "nozzle",
          "solver",
          "rest_density",
          "stiffness",
          "near_stiffness",
          "viscosity",
          "surface_tension",
          "radius",
          "dt",
          "cfl",
          "min_dt",
          "xsph",
          "wall_friction",
          "density_tolerance",
          "divergence_tolerance",
          "max_density_tolerance",
          "max_iterations",
          "reorder_interval"}},
        {"block", {"min", "max", "spacing", "velocity"}},
        {"sphere", {"center", "radius", "spacing", "velocity"}},
        {"nozzle", {"at", "direction", "radius", "speed", "from", "to", "spacing"}},
        {"obstacle",
         {"mesh", "scale", "translate", "box", "min", "max", "inside", "plane", "point", "normal",
          "sphere", "center", "radius", "maps", "friction", "texture"}},
        {"camera", {"eye", "target", "up", "fov"}},
        {"light", {"position", "intensity", "color"}},
        {"output",
         {"obj", "ply", "png", "rib", "surface", "resolution", "visibility", "field", "color",
          "particles"}},
    };
    return blocks;
}

const KeywordBlock* findKeywordBlock(std::string_view block) {
    for (const auto& b : sceneKeywordBlocks())
        if (b.block == block) return &b;
    return nullptr;
}

namespace {
std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
            diag = up;
        }
    }
    return row[b.size()];
}
}  // namespace

std::string_view nearestKeyword(std::string_view block, std::string_view word) {
    const KeywordBlock* b = findKeywordBlock(block);
    if (!b || word.size() > 64) return {};
    std::string_view best;
    std::size_t best_d = 3;
    for (auto k : b->keywords) {
        const std::size_t d = editDistance(word, k);
        if (d < best_d) {
            best_d = d;
            best = k;
        }
    }
    return best;
}

}  // namespace tomato
