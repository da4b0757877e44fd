#pragma once
// The files of one frame, as `tomato run` writes them into its output folder
// (docs/user-guide.md): cloth_<name>_<frame>.obj, fluid_<name>_<frame>.ply,
// surface_<frame>.obj/.ply and frame_<frame>.rib, each through its writer (obj_writer.h,
// ply_writer.h, rib_writer.h), each atomic. The studio's export writes the same files
// through the same function. PNG frames need the renderer (src/render) and are written
// by its callers.
#include <filesystem>
#include <optional>
#include <string>

#include "scene/scene_desc.h"

namespace tomato {
class World;
}

namespace tomato::io {

// prefix + the frame as four digits + ext: frameName("frame_", 7, ".png") is
// "frame_0007.png".
std::string frameName(const std::string& prefix, int frame, const std::string& ext);

// What the RIB files of a run share: their view is fixed at the first frame written
// (the scene's camera, or one that frames the scene's bounds then), so that a scene
// without a camera block does not get a camera that follows it around.
struct RibOutput {
    bool on = false;
    bool caustics = false;
    std::optional<CameraDesc> camera;
};

// Writes frame `frame` of `world` into `dir`: the files its scene's output block asks
// for, and the RIB file when rib.on.
void writeFrame(const World& world, const std::filesystem::path& dir, int frame, RibOutput& rib);

}  // namespace tomato::io
