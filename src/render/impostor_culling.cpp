#include "render/impostor_culling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tomato::render {

std::vector<Index> visibleImpostors(const Vec3Array& x, float radius, const ImpostorView& v) {
    const auto n = static_cast<Index>(x.size());
    // View-space centres and the distances of their nearest points along the view
    // ray (the depth sphere.vert gives the sprite).
    std::vector<Eigen::Vector3f> c(x.size());
    std::vector<float> front(x.size());
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (Index i = 0; i < n; ++i) {
        c[i] = (v.view * x[i].cast<float>().homogeneous()).head<3>();
        const float d = c[i].norm();
        front[i] = -c[i].z() * (d > radius ? 1.0f - radius / d : 0.0f);
        lo = std::min(lo, front[i]);
        hi = std::max(hi, front[i]);
    }
    // Nearest first: a bucket sort on the front depth (4096 buckets), stable.
    constexpr int kBuckets = 4096;
    const float scale = hi > lo ? (kBuckets - 1) / (hi - lo) : 0.0f;
    std::vector<Index> start(kBuckets + 1, 0), order(x.size());
    auto bucket = [&](Index i) { return static_cast<int>((front[i] - lo) * scale); };
    for (Index i = 0; i < n; ++i) ++start[bucket(i) + 1];
    for (int b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
    for (Index i = 0; i < n; ++i) order[start[bucket(i)]++] = i;

    // Pixels per unit of x / z: f = P11 h / 2. A disc of radius r f / z about the
    // projected centre lies inside the sphere's true outline (which is that wide on the
    // axis and wider off it), so every pixel of it is drawn at the disc's depth.
    const float f = v.projection(1, 1) * static_cast<float>(v.height) / 2;
    float inner_min = std::numeric_limits<float>::infinity();
    for (Index i = 0; i < n; ++i)
        if (-c[i].z() > radius) inner_min = std::min(inner_min, radius * f / -c[i].z());
    // Cells of about half the smallest disc radius: each disc then covers whole cells.
    const int cell = std::max(1, static_cast<int>(inner_min / 2));
    const int gw = (v.width + cell - 1) / cell, gh = (v.height + cell - 1) / cell;
    std::vector<float> cover(static_cast<std::size_t>(gw) * gh,
                             std::numeric_limits<float>::infinity());

    std::vector<Index> keep;
    keep.reserve(x.size());
    for (Index i : order) {
        const float z = -c[i].z();
        if (z <= radius) {  // at or behind the eye: left to the clipper
            keep.push_back(i);
            continue;
        }
        const Eigen::Vector4f clip = v.projection * c[i].homogeneous();
        const float px = (0.5f * clip.x() / clip.w() + 0.5f) * v.width;
        const float py = (0.5f * clip.y() / clip.w() + 0.5f) * v.height;
        const float inner = radius * f / z;
        // The sprite's half size (sphere.vert's gl_PointSize, at least 2 pixels).
        const float half = 0.5f * std::max(2.0f, v.sprite_scale * 2 * inner);
        const int x0 = std::max(0, static_cast<int>(std::floor((px - half) / cell)));
        const int x1 = std::min(gw - 1, static_cast<int>(std::floor((px + half) / cell)));
        const int y0 = std::max(0, static_cast<int>(std::floor((py - half) / cell)));
        const int y1 = std::min(gh - 1, static_cast<int>(std::floor((py + half) / cell)));
        if (x0 > x1 || y0 > y1) continue;  // off the image
        bool hidden = true;
        for (int gy = y0; gy <= y1 && hidden; ++gy)
            for (int gx = x0; gx <= x1 && hidden; ++gx)
                hidden = cover[static_cast<std::size_t>(gy) * gw + gx] < front[i];
        if (hidden) continue;
        keep.push_back(i);
        // The cells whose four corners lie in the disc now show this particle or nearer.
        const float r2 = inner * inner;
        for (int gy = y0; gy <= y1; ++gy) {
            const float ya = static_cast<float>(gy * cell) - py, yb = ya + cell;
            const float dy = std::max(ya * ya, yb * yb);
            for (int gx = x0; gx <= x1; ++gx) {
                const float xa = static_cast<float>(gx * cell) - px, xb = xa + cell;
                if (std::max(xa * xa, xb * xb) + dy > r2) continue;
                float& d = cover[static_cast<std::size_t>(gy) * gw + gx];
                d = std::min(d, front[i]);
            }
        }
    }
    return keep;
}

}  // namespace tomato::render
