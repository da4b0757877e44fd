#pragma once
// The scene-language writer: SceneDesc -> text, the inverse of scene/scene_parser.h.
// parseSceneString(writeScene(s)) == s for every SceneDesc the parser produces (and
// for hand-built ones whose fields are consistent with their shape/kind: fields that do
// not apply to an object's shape are not written). Doubles are printed in their
// shortest form that reads back to the same bits (std::to_chars).
#include <string>

#include "scene/scene_desc.h"

namespace tomato {

std::string writeScene(const SceneDesc& scene);

// A double as the scene language writes it ("0.1", "-0", "1e-300").
std::string formatReal(double v);
// A string literal with quotes, backslashes, newlines, tabs escaped.
std::string quoteString(const std::string& s);

}  // namespace tomato
