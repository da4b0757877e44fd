#pragma once
// Vertex picking in the viewport (thesis 9.3.2: the user grabs a cloth vertex and pulls
// it): the nearest cloth vertex under the cursor, measured in screen space, and the
// point under the cursor at the grabbed vertex's depth, which becomes the target of the
// cloth's drag spring (cloth::DragForce). Plain math on render::View, no Qt, no GL.
#include <optional>
#include <vector>

#include "render/renderer.h"

namespace tomato::studio {

struct PickedVertex {
    int cloth = -1;
    Index vertex = -1;
    double distance_px = 0;  // from the cursor, on screen
};

// The vertex of `cloths` (each cloth's positions) whose projection is closest to pixel
// (px, py) of a width x height image, among those in front of the camera and within
// `radius_px`; nothing when none is.
std::optional<PickedVertex> pickVertex(const render::View& view, int width, int height,
                                       const std::vector<const Vec3Array*>& cloths, double px,
                                       double py, double radius_px);

// The point under pixel (px, py) on the plane through `anchor` facing the camera.
Vec3 pointUnderCursor(const render::View& view, int width, int height, double px, double py,
                      const Vec3& anchor);

}  // namespace tomato::studio
