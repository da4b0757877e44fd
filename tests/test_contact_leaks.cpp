// The leak check (contact/leak_check.h): its segment-triangle crossing test against
// simple cases, and its grid against the brute-force use of the same test.
#include <gtest/gtest.h>

#include <random>

#include "contact/leak_check.h"

namespace tomato::contact {
namespace {

TEST(LeakCheck, CrossingTestOnAStaticTriangle) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 0, 1);
    const auto cross = [&](const Vec3& p0, const Vec3& p1) {
        return pathCrossesTriangle(p0, p1, a, b, c, a, b, c);
    };
    EXPECT_TRUE(cross(Vec3(0.2, 1, 0.2), Vec3(0.2, -1, 0.2)));
    EXPECT_TRUE(cross(Vec3(0.2, -1, 0.2), Vec3(0.3, 1, 0.3)));
    EXPECT_FALSE(cross(Vec3(0.8, 1, 0.8), Vec3(0.8, -1, 0.8)));     // beside the triangle
    EXPECT_FALSE(cross(Vec3(0.2, 1, 0.2), Vec3(0.2, 0.001, 0.2)));  // stops above
    EXPECT_FALSE(cross(Vec3(0.2, 1, 0.2), Vec3(0.2, 0, 0.2)));      // ends on it: no passage
}

TEST(LeakCheck, CrossingTestInAMovingTrianglesFrame) {
    // The triangle rises past a particle that stays still: a crossing.
    const Vec3 a0(0, 0, 0), b0(1, 0, 0), c0(0, 0, 1), up(0, 2, 0);
    const Vec3 p(0.2, 1, 0.2);
    EXPECT_TRUE(pathCrossesTriangle(p, p, a0, b0, c0, a0 + up, b0 + up, c0 + up));
    // The particle rides along with it: none.
    EXPECT_FALSE(pathCrossesTriangle(p, p + up, a0, b0, c0, a0 + up, b0 + up, c0 + up));
}

TEST(LeakCheck, GridCountsWhatBruteForceCounts) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<Real> u(0, 1), d(-0.05, 0.05);
    // A crumpled sheet of 200 triangles and a static wall of 2.
    Vec3Array xs, xe, wall{Vec3(-5, -5, 0.5), Vec3(5, -5, 0.5), Vec3(0, 5, 0.5)};
    std::vector<std::array<Index, 3>> tris, wall_tris{{0, 1, 2}};
    const int n = 10;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            xs.push_back(Vec3(Real(i) / n, 0.5 + d(rng), Real(j) / n));
            xe.push_back(xs.back() + Vec3(d(rng), d(rng), d(rng)));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            tris.push_back({a, a + n + 1, a + 1});
            tris.push_back({a + 1, a + n + 1, a + n + 2});
        }
    Membrane sheet, w;
    sheet.x_start = &xs, sheet.x_end = &xe, sheet.triangles = &tris;
    w.x_start = w.x_end = &wall, w.triangles = &wall_tris;
    Vec3Array p0, p1;
    for (int k = 0; k < 5000; ++k) {
        p0.push_back(Vec3(u(rng), u(rng), u(rng)));
        const Real len = k % 10 == 0 ? 1.0 : 0.08;  // a few long paths
        p1.push_back(p0.back() + len * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
    }
    long long brute = 0;
    for (std::size_t i = 0; i < p0.size(); ++i) {
        bool hit = false;
        for (const auto& t : tris)
            hit |= pathCrossesTriangle(p0[i], p1[i], xs[t[0]], xs[t[1]], xs[t[2]], xe[t[0]],
                                       xe[t[1]], xe[t[2]]);
        hit |=
            pathCrossesTriangle(p0[i], p1[i], wall[0], wall[1], wall[2], wall[0], wall[1], wall[2]);
        brute += hit;
    }
    LeakCheck check;
    EXPECT_GT(brute, 100);
    EXPECT_EQ(check.count(p0, p1, {sheet, w}), brute);
}

}  // namespace
}  // namespace tomato::contact
