#include "vertex_picking.h"

#include <Eigen/LU>
#include <cmath>

namespace tomato::studio {

std::optional<PickedVertex> pickVertex(const render::View& view, int width, int height,
                                       const std::vector<const Vec3Array*>& cloths, double px,
                                       double py, double radius_px) {
    std::optional<PickedVertex> best;
    for (int c = 0; c < static_cast<int>(cloths.size()); ++c) {
        const Vec3Array& x = *cloths[c];
        for (Index i = 0; i < static_cast<Index>(x.size()); ++i) {
            double sx = 0, sy = 0;
            if (!view.project(x[i], width, height, sx, sy)) continue;
            const double d = std::hypot(sx - px, sy - py);
            if (d <= radius_px && (!best || d < best->distance_px)) best = PickedVertex{c, i, d};
        }
    }
    return best;
}

Vec3 pointUnderCursor(const render::View& view, int width, int height, double px, double py,
                      const Vec3& anchor) {
    // The cursor's ray: unproject the pixel at the near and far planes (NDC z = -1, 1).
    const Eigen::Matrix4d inv = (view.projection * view.view).cast<double>().inverse();
    // The inverse of View::project's pixel mapping.
    const double nx = 2.0 * px / width - 1.0, ny = 1.0 - 2.0 * py / height;
    auto unproject = [&](double z) {
        const Eigen::Vector4d p = inv * Eigen::Vector4d(nx, ny, z, 1.0);
        return Vec3(p.head<3>() / p.w());
    };
    const Vec3 a = unproject(-1), b = unproject(1);
    const Vec3 dir = (b - a).normalized();
    // The camera's forward axis is the view matrix's third row, negated.
    const Vec3 forward = -view.view.cast<double>().row(2).head<3>().transpose().normalized();
    const double denom = dir.dot(forward);
    if (std::abs(denom) < 1e-12) return anchor;
    const double t = (anchor - a).dot(forward) / denom;
    return a + t * dir;
}

}  // namespace tomato::studio
