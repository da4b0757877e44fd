// Impostor culling (render/impostor_culling.h): a particle is left out only when every
// pixel its sprite could touch already shows a nearer particle's disc, checked here by
// brute force over the pixels; the particles are returned nearest first; and a dense
// block seen from outside keeps little more than its visible faces.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "render/impostor_culling.h"
#include "render/renderer.h"

using namespace tomato;
using namespace tomato::render;

namespace {

constexpr int kW = 160, kH = 120;
constexpr float kRadius = 0.01f;

// A block of nx * ny * nz particles `spacing` apart, slightly jittered so that depths
// differ; defaultView sees it from the front and above.
Vec3Array block(int nx, int ny, int nz, Real spacing) {
    Vec3Array x;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const Real jitter = 0.002 * std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
                x.emplace_back(spacing * i + jitter, spacing * j - jitter,
                               spacing * k + 0.5 * jitter);
            }
    return x;
}

ImpostorView viewOf(const Vec3Array& x) {
    AABB b;
    for (const Vec3& p : x) b.expand(p);
    const View v = defaultView(b, Real(kW) / kH);
    ImpostorView iv;
    iv.view = v.view;
    iv.projection = v.projection;
    iv.width = kW;
    iv.height = kH;
    return iv;
}

struct Projected {
    float px, py, inner, half, front;
};

// The same quantities the renderer draws with (shaders/sphere.vert): window position,
// the disc inside the sphere's outline, the sprite's half size, the front depth.
Projected project(const Vec3& p, const ImpostorView& v) {
    const Eigen::Vector3f c = (v.view * p.cast<float>().homogeneous()).head<3>();
    const Eigen::Vector4f clip = v.projection * c.homogeneous();
    const float f = v.projection(1, 1) * kH / 2, z = -c.z();
    Projected q;
    q.px = (0.5f * clip.x() / clip.w() + 0.5f) * kW;
    q.py = (0.5f * clip.y() / clip.w() + 0.5f) * kH;
    q.inner = kRadius * f / z;
    q.half = 0.5f * std::max(2.0f, v.sprite_scale * 2 * q.inner);
    q.front = z * (1 - kRadius / c.norm());
    return q;
}

}  // namespace

// Touching spheres (spacing 2r, as a fluid at rest): deeper layers show through the
// gaps between the front discs, so many particles are partly visible.
TEST(ImpostorCulling, NoLeftOutParticleCouldShow) {
    const Vec3Array x = block(12, 10, 12, 2 * kRadius);
    const ImpostorView v = viewOf(x);
    const std::vector<Index> keep = visibleImpostors(x, kRadius, v);
    std::vector<Projected> q;
    for (const Vec3& p : x) q.push_back(project(p, v));
    std::set<Index> kept(keep.begin(), keep.end());
    ASSERT_EQ(kept.size(), keep.size()) << "a particle is listed twice";
    int checked = 0;
    for (Index i = 0; i < static_cast<Index>(x.size()); ++i) {
        if (kept.count(i)) continue;
        // Every pixel centre of the left-out sprite lies in the disc of a kept, nearer
        // particle (so the depth test hides it there).
        const Projected& a = q[i];
        for (int py = std::max(0, int(std::floor(a.py - a.half)));
             py <= std::min(kH - 1, int(std::floor(a.py + a.half))); ++py)
            for (int px = std::max(0, int(std::floor(a.px - a.half)));
                 px <= std::min(kW - 1, int(std::floor(a.px + a.half))); ++px) {
                const float cx = px + 0.5f, cy = py + 0.5f;
                bool hidden = false;
                for (Index j : keep) {
                    const Projected& b = q[j];
                    if (b.front < a.front && std::hypot(cx - b.px, cy - b.py) < b.inner) {
                        hidden = true;
                        break;
                    }
                }
                ASSERT_TRUE(hidden)
                    << "particle " << i << " could show at pixel " << px << "," << py;
                ++checked;
            }
    }
    EXPECT_GT(checked, 0);
}

TEST(ImpostorCulling, NearestFirstAndMostOfABlockHidden) {
    // Overlapping spheres (spacing 1.2 r): each layer hides the ones behind it.
    const Vec3Array x = block(12, 10, 12, 1.2 * kRadius);
    const ImpostorView v = viewOf(x);
    const std::vector<Index> keep = visibleImpostors(x, kRadius, v);
    // Ordered by front depth up to the bucket width (a 4096th of the depth range).
    float lo = 1e30f, hi = -1e30f;
    for (const Vec3& p : x) {
        lo = std::min(lo, project(p, v).front);
        hi = std::max(hi, project(p, v).front);
    }
    const float bucket = (hi - lo) / 4095;
    for (std::size_t k = 1; k < keep.size(); ++k)
        EXPECT_LE(project(x[keep[k - 1]], v).front, project(x[keep[k]], v).front + bucket);
    // Seen from the front and above, the 12 x 10 x 12 block shows its front face
    // (12 * 10) and its top (12 * 12), and some of the layer under each: far fewer than
    // its 1440 particles, and no fewer than the front face.
    EXPECT_LT(keep.size(), 500u);
    EXPECT_GE(keep.size(), 120u);
}

TEST(ImpostorCulling, NothingOccludesALoneParticleOrOneOffTheImage) {
    Vec3Array x = {Vec3(0, 0, 0), Vec3(0.2, 0, 0)};
    ImpostorView v = viewOf(x);
    EXPECT_EQ(visibleImpostors(x, kRadius, v).size(), 2u);
    x.push_back(Vec3(1000, 0, 0));  // far outside the view
    EXPECT_EQ(visibleImpostors(x, kRadius, v).size(), 2u);
}
