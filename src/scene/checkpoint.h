#pragma once
// Checkpoints of a run (`tomato run --checkpoint-every N`, `--resume DIR`): the complete
// state between two frames, enough that a resumed run writes frames byte-identical to an
// uninterrupted one with the same thread count (docs/cluster.md).
//
// File format (checkpoint.bin), all integers little-endian:
//   "TOMATOCK" | u32 version | u32 byte-order mark 0x01020304 | u64 scene hash |
//   u64 payload size | u64 FNV-1a 64 of the payload | payload
// The scene hash is FNV-1a 64 of the scene as the writer prints it, so a checkpoint of
// another scene (or of an edited one) is refused. The payload, version 2: the World's
// counters and events, each cloth (state, history, integrator state, dt, clock) and each
// fluid (every particle array, emission clock, order, solver warm start) by name, then
// the run's accumulated report frames (version 2: with each cloth's contacts and intersections) and
// the RIB camera fixed at the first frame. A later version appends fields and bumps the version; a
// reader refuses versions it does not know. Every failure to read is a CheckpointError naming the
// file and what is wrong.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "scene/run_report.h"
#include "scene/scene_desc.h"
#include "scene/world.h"

namespace tomato {

class CheckpointError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kCheckpointVersion = 2;

// What the runner keeps beside the World: the report so far and the RIB view.
struct RunProgress {
    RunReport report;  // frames, events so far (stages and wall times are not kept)
    std::optional<CameraDesc> rib_camera;
    int checkpoint_every = 0;
    int threads = 0;         // OpenMP threads of the run that wrote it
    std::string scene_file;  // the scene as the run was given it (`--resume DIR` alone)
};

// FNV-1a 64 of writeScene(scene): identifies the scene a checkpoint belongs to.
std::uint64_t sceneHash(const SceneDesc& scene);

// The file's bytes (header and payload) for the World after its last frame; the runner
// writes them atomically (io/atomic_file.h: a temporary file, then rename).
std::string encodeCheckpoint(const World& world, const RunProgress& progress);

// Restores `world` (freshly built from the same scene) and `progress` from the bytes of
// a checkpoint; `name` names the file in messages. Throws CheckpointError (truncated,
// checksum mismatch, foreign scene, unknown version, data that does not fit the scene);
// `world` is then unusable and must be rebuilt.
void decodeCheckpoint(const std::string& bytes, const std::string& name, World& world,
                      RunProgress& progress);
// The scene file the checkpoint's run was given (header and checksum checked, the scene
// not): what `tomato run --resume DIR` builds the World from.
std::string checkpointSceneFile(const std::string& bytes, const std::string& name);
// The file's bytes; CheckpointError when it cannot be read.
std::string readCheckpointBytes(const std::string& path);

}  // namespace tomato
