#pragma once
// Which fluid particles the renderer draws, and in which order (docs/rendering.md,
// "PNG frames"). The impostors (shaders/sphere.*) are discs at their sphere's nearest
// depth, so a particle whose whole sprite lies behind discs already drawn nearer can
// never show: in a fluid seen from outside that is almost all of them, and llvmpipe
// spends its time on the rasterisation of those sprites, not on their shading.
// Particles are ordered nearest first (a bucket sort on the view depth) and each
// one's sprite is tested against a coarse screen grid that records, per cell, the
// depth of the nearest disc covering the whole cell; a particle behind all the cells
// its sprite touches is left out, the others are kept and cover the cells inside
// their disc. The result is the picture the full draw gives, with the hidden
// particles skipped; only the other particles' discs are occluders (cloths and
// obstacles are not), so it never leaves out a particle that could show.
#include <Eigen/Core>
#include <vector>

#include "core/types.h"

namespace tomato::render {

struct ImpostorView {
    Eigen::Matrix4f view, projection;  // as in View (renderer.h)
    int width = 0, height = 0;         // pixels
    float sprite_scale = 1.1f;         // sprite diameter over the projected 2 r f / z (sphere.vert)
};

// Indices of the particles (centres `x`, all of radius `radius`) to draw, nearest first.
std::vector<Index> visibleImpostors(const Vec3Array& x, float radius, const ImpostorView& v);

}  // namespace tomato::render
