#pragma once
// Confinement of a run to one folder (`tomato run --confine DIR`, the default of every
// sweep task; docs/cluster.md "Scenes from others"): a farm runs scenes it did not write,
// so every file a scene makes tomato read or write (include, cloth and obstacle mesh,
// friction and height maps, textures) and the output folder must lie inside DIR once
// `..` and symbolic links are resolved (std::filesystem::weakly_canonical). A refused
// path is named in the error; nothing is read from it. Also the sniff that keeps a file
// that is no scene from being quoted in "unknown keyword" messages.
#include <string>

#include "scene/scene_desc.h"

namespace tomato {

// Whether `path` (resolved against the working folder) lies inside folder `dir` after
// both are resolved; `dir` itself counts as inside.
bool insideFolder(const std::string& path, const std::string& dir);

// Throws InputError listing every mesh, map and texture of the scene that lies outside
// `dir` (named with the object that uses it and the path it resolves to).
void confineScene(const SceneDesc& scene, const std::string& dir);

// Whether text starts, after blanks and # comments, with a word of the scene language
// (or a closing brace): false for a password file, a binary or an image.
bool looksLikeSceneText(const std::string& text);

}  // namespace tomato
