#pragma once
// Fluid particles as binary little-endian PLY (fluid_<name>_<frame>.ply; thesis 9.1's
// particles for Blender, Houdini and ParaView). One vertex element, float properties
// x y z vx vy vz density pressure; header documented in docs/fluid.md. Needs only core.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato::io {

// Writes through a temporary file renamed into place. Throws tomato::InputError when the
// arrays differ in length or a value is not finite (nothing is written then), and
// std::runtime_error when the file cannot be written.
void writeFluidPly(const std::string& path, const Vec3Array& x, const Vec3Array& v,
                   const std::vector<Real>& density, const std::vector<Real>& pressure);

// A triangle mesh with per-vertex normals as binary little-endian PLY (surface_<frame>.ply):
// vertex x y z nx ny nz (float), face vertex_indices (uchar count, int indices). Throws
// like writeFluidPly on non-finite values.
void writeMeshPly(const std::string& path, const Vec3Array& x, const Vec3Array& normals,
                  const std::vector<std::array<Index, 3>>& triangles);

}  // namespace tomato::io
