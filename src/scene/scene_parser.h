#pragma once
// The scene-language parser: text (docs/scene-language.md) -> validated SceneDesc.
// The grammar is grammar/scene.y (Bison, C++ skeleton) and grammar/scene.l (Flex,
// reentrant); this is its public face. Every function throws tomato::InputError carrying
// ALL diagnostics found ("file:line:col: error: ..."): syntax errors (the parser recovers
// at the next keyword and goes on), then, when the syntax was clean, every finding of
// validateScene (scene/scene_validation.h). Nothing is returned on error.
#include <cstddef>
#include <string>

#include "scene/scene_desc.h"

namespace tomato {

struct SceneParseOptions {
    // `include "file"` reads files relative to the including file. Off for untrusted
    // text (the fuzzer): an include is then an error.
    bool allow_includes = true;
    int max_include_depth = 16;
    std::size_t max_file_bytes = 64u << 20;  // per file, included or not
    // Keep statements this build cannot honour yet (obstacle
    // maps and friction; scene_validation.h) instead of rejecting them: for editors that
    // load and save scenes, not for runs.
    bool accept_unavailable = false;
    // Non-empty: `include` may only read files inside this folder, after `..` and
    // symbolic links are resolved (scene/scene_confinement.h; `tomato run --confine`).
    std::string confine;
};

// Reads and parses a scene file; sets SceneDesc::source_file to `path`.
SceneDesc parseSceneFile(const std::string& path);
SceneDesc parseSceneFile(const std::string& path, const SceneParseOptions& options);

// Parses scene text. `filename` names it in diagnostics and anchors relative includes
// and mesh paths (SceneDesc::source_file is set to it unless it is "<string>").
SceneDesc parseSceneString(const std::string& text, const std::string& filename = "<string>");
SceneDesc parseSceneString(const std::string& text, const std::string& filename,
                           const SceneParseOptions& options);

}  // namespace tomato
