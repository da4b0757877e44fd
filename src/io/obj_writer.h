#pragma once
// Wavefront OBJ output of a triangle mesh (cloth_<name>_<frame>.obj,
// surface_<frame>.obj): positions, optional per-vertex normals, 1-based faces.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato::io {

// Throws std::runtime_error (and writes nothing) when a position is not finite: a NaN
// must never reach an output file.
void writeObj(const std::string& path, const Vec3Array& positions,
              const std::vector<std::array<Index, 3>>& triangles, bool with_normals = true,
              const std::string& object_name = "");

// The same with the caller's normals, one per position (surface_<frame>.obj: the normals
// of the fluid surface come from its field's gradient).
void writeObj(const std::string& path, const Vec3Array& positions, const Vec3Array& normals,
              const std::vector<std::array<Index, 3>>& triangles,
              const std::string& object_name = "");

// Area-weighted vertex normals (zero-area triangles contribute nothing).
Vec3Array vertexNormals(const Vec3Array& positions,
                        const std::vector<std::array<Index, 3>>& triangles);

}  // namespace tomato::io
