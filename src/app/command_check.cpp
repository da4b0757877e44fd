#include <ostream>

#include "app/commands.h"
#include "core/error.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::app {

int checkScene(const std::string& scene_path, std::ostream& out, std::ostream& err) {
    try {
        SceneDesc scene = parseSceneFile(scene_path);
        // Building the world imports meshes and checks what needs geometry (pins on a
        // mesh), so `check` catches everything `run` would reject before it starts.
        World world(scene);
        out << scene_path << ": ok: scene \"" << scene.name << "\", " << scene.cloths.size()
            << " cloth(s), " << scene.fluids.size() << " fluid(s), " << scene.obstacles.size()
            << " obstacle(s), " << scene.frameCount() << " frame(s)\n";
        return kOk;
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
}

}  // namespace tomato::app
