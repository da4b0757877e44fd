// Cloth against cloth (src/contact/cloth_collisions.h) on two free sheets driven through
// each other: the corrected paths end without any triangle–triangle intersection (the
// independent test of contact/triangle_intersection.h), linear momentum is kept, and one
// and two threads give the same bits. Also the triangle–triangle test itself against a
// brute-force reference (segments against triangles).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cloth/cloth_mesh.h"
#include "contact/cloth_collisions.h"
#include "contact/point_triangle.h"
#include "contact/triangle_intersection.h"
#include "spatial/box_pairs.h"

namespace tomato::contact {
namespace {

struct Sheet {
    cloth::ClothMesh mesh;
    std::vector<Real> masses, inverse;
    Vec3Array start, end;
};

// A grid sheet at height y, tilted by `tilt` about z, moving by `dy` (plus noise).
Sheet makeSheet(int n, Real y, Real tilt, Real dy, std::uint64_t seed) {
    Sheet s;
    s.mesh = cloth::makeGrid(n, n, 0.3, 0.3, Vec3(0, 0, 0));
    s.masses = cloth::lumpedMasses(s.mesh, 0.1);
    for (Real m : s.masses) s.inverse.push_back(1 / m);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> noise(-0.002, 0.002);
    for (const Vec3& r : s.mesh.rest) {
        const Vec3 p(r.x(), y + std::tan(tilt) * r.x(), r.z());
        s.start.push_back(p);
        s.end.push_back(p + Vec3(noise(rng), dy + noise(rng), noise(rng)));
    }
    return s;
}

struct Outcome {
    std::vector<Vec3Array> end, dv;
    ClothCollisionStats stats;
    std::vector<long long> contacts;
};

Outcome solveSheets(Sheet& a, Sheet& b, Real h, int impulse_passes = 4) {
    ClothCollisionSettings settings;
    settings.impulse_passes = impulse_passes;
    ClothCollisions solver({{&a.mesh.triangles, &a.inverse, 0.002, 0.2, true},
                            {&b.mesh.triangles, &b.inverse, 0.002, 0.2, true}},
                           settings);
    Outcome o;
    o.end = {a.end, b.end};
    o.contacts.assign(2, 0);
    o.stats = solver.solve({&a.start, &b.start}, {&o.end[0], &o.end[1]}, h, o.dv, o.contacts);
    return o;
}

Vec3 momentum(const Sheet& s, const Vec3Array& end) {
    Vec3 p = Vec3::Zero();
    for (std::size_t i = 0; i < end.size(); ++i) p += s.masses[i] * (end[i] - s.start[i]);
    return p;
}

long long intersections(const Sheet& a, const Vec3Array& xa, const Sheet& b, const Vec3Array& xb) {
    const std::vector<long long> c =
        countIntersections({{&xa, &a.mesh.triangles}, {&xb, &b.mesh.triangles}}, {1, 1});
    return c[0] + c[1];
}

TEST(ClothCollisions, SheetsDrivenThroughEachOtherEndApart) {
    // 1 cm apart, the lower one tilted; each moves 2 cm towards the other: uncorrected,
    // they cross everywhere.
    // Impulses alone, and the fail-safe alone (no impulse pass: every hit goes to the
    // rigid impact zones).
    for (const auto& [speed, passes] :
         {std::pair{0.007, 4}, std::pair{0.02, 4}, std::pair{0.02, 0}}) {
        Sheet a = makeSheet(12, 0, 0.02, speed, 1), b = makeSheet(12, 0.01, 0, -speed, 2);
        ASSERT_EQ(intersections(a, a.start, b, b.start), 0);
        // Uncorrected, they cross: intersecting at the end, or already through.
        auto meanY = [](const Vec3Array& x) {
            Real y = 0;
            for (const Vec3& p : x) y += p.y();
            return y / Real(x.size());
        };
        ASSERT_TRUE(intersections(a, a.end, b, b.end) > 0 || meanY(a.end) > meanY(b.end));
        const Vec3 p0 = momentum(a, a.end) + momentum(b, b.end);
        const Outcome o = solveSheets(a, b, 0.01, passes);
        if (passes == 0) {
            EXPECT_GT(o.stats.zones, 0);
        }
        EXPECT_EQ(intersections(a, o.end[0], b, o.end[1]), 0) << "speed " << speed;
        EXPECT_LT(meanY(o.end[0]), meanY(o.end[1])) << "the sheets passed through each other";
        EXPECT_GT(o.stats.contacts, 0);
        EXPECT_GT(o.contacts[0], 0);
        EXPECT_GT(o.contacts[1], 0);
        const Vec3 p1 = momentum(a, o.end[0]) + momentum(b, o.end[1]);
        EXPECT_LT((p1 - p0).norm(), 1e-12)
            << "momentum " << p0.transpose() << " -> " << p1.transpose();
        std::printf(
            "speed %g, %d passes: contacts %lld, unresolved %lld, zones %d, candidates %lld\n",
            speed, passes, o.stats.contacts, o.stats.unresolved, o.stats.zones, o.stats.candidates);
    }
}

TEST(ClothCollisions, OneAndTwoThreadsAgree) {
    const int saved = omp_get_max_threads();
    Sheet a = makeSheet(32, 0, 0.02, 0.007, 3), b = makeSheet(32, 0.01, 0, -0.007, 4);
    omp_set_num_threads(1);
    const Outcome one = solveSheets(a, b, 0.01);
    omp_set_num_threads(2);
    const Outcome two = solveSheets(a, b, 0.01);
    omp_set_num_threads(saved);
    ASSERT_GT(one.stats.candidates, 2048);  // the CCD pass runs in parallel
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(one.end[k], two.end[k]);
        EXPECT_EQ(one.dv[k], two.dv[k]);
    }
    EXPECT_EQ(one.stats.contacts, two.stats.contacts);
    EXPECT_EQ(intersections(a, one.end[0], b, one.end[1]), 0);
}

TEST(ClothCollisions, PinnedVerticesNeverMove) {
    Sheet a = makeSheet(10, 0, 0.02, 0.02, 5), b = makeSheet(10, 0.01, 0, -0.02, 6);
    for (Index i : cloth::gridCorners(10, 10)) {
        a.inverse[std::size_t(i)] = 0;
        a.end[std::size_t(i)] = a.start[std::size_t(i)];
    }
    const Outcome o = solveSheets(a, b, 0.01);
    for (Index i : cloth::gridCorners(10, 10)) {
        EXPECT_EQ(o.end[0][std::size_t(i)], a.start[std::size_t(i)]);
        EXPECT_EQ(o.dv[0][std::size_t(i)], Vec3::Zero());
    }
    EXPECT_EQ(intersections(a, o.end[0], b, o.end[1]), 0);
}

// Reference: two triangles intersect when an edge of one meets the other (closed), which
// covers every non-coplanar case; tested on random triangles and near-touching ones.
bool segmentMeetsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                          const Vec3& c) {
    // Bisection-free: the segment meets the triangle when its distance to it is zero;
    // sample-free closed form through the plane crossing.
    const Vec3 n = (b - a).cross(c - a);
    const Real dp = n.dot(p - a), dq = n.dot(q - a);
    if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0)) return false;
    if (dp == dq) return false;  // in the plane: not generated by the random sets
    const Vec3 x = p + (dp / (dp - dq)) * (q - p);
    return squaredDistanceToTriangle(x, a, b, c) < 1e-24;
}

TEST(TriangleIntersection, AgreesWithEdgeCrossingReference) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<Real> u(0, 1);
    auto v = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    int agree = 0, yes = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 a0 = v(), a1 = v(), a2 = v(), b0 = v(), b1 = v(), b2 = v();
        const bool ref =
            segmentMeetsTriangle(a0, a1, b0, b1, b2) || segmentMeetsTriangle(a1, a2, b0, b1, b2) ||
            segmentMeetsTriangle(a2, a0, b0, b1, b2) || segmentMeetsTriangle(b0, b1, a0, a1, a2) ||
            segmentMeetsTriangle(b1, b2, a0, a1, a2) || segmentMeetsTriangle(b2, b0, a0, a1, a2);
        const bool got = trianglesIntersect(a0, a1, a2, b0, b1, b2);
        agree += ref == got;
        yes += ref;
        EXPECT_EQ(got, trianglesIntersect(b0, b1, b2, a0, a1, a2));
    }
    EXPECT_GT(yes, 1000);
    EXPECT_EQ(agree, 20000);
    // Coplanar: overlapping and apart.
    EXPECT_TRUE(trianglesIntersect({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 0}, {2, 0.2, 0},
                                   {0.2, 2, 0}));
    EXPECT_FALSE(
        trianglesIntersect({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, 2, 0}));
}

TEST(BoxPairs, MatchesAllPairs) {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<Real> u(0, 1), s(0, 0.08);
    std::vector<AABB> a(400), b(300);
    for (auto* set : {&a, &b})
        for (AABB& box : *set) {
            const Vec3 c(u(rng), u(rng), u(rng));
            box.expand(c);
            box.expand(c + Vec3(s(rng), s(rng), s(rng)) * (u(rng) < 0.02 ? 10 : 1));
        }
    std::vector<std::pair<Index, Index>> got, want;
    spatial::overlappingBoxPairs(a, &b, 0.05, got);
    std::sort(got.begin(), got.end());
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j)
            if (a[i].overlaps(b[j])) want.push_back({Index(i), Index(j)});
    EXPECT_EQ(got, want);
    spatial::overlappingBoxPairs(a, nullptr, 0.05, got);
    std::sort(got.begin(), got.end());
    want.clear();
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = i + 1; j < a.size(); ++j)
            if (a[i].overlaps(a[j])) want.push_back({Index(i), Index(j)});
    EXPECT_EQ(got, want);
}

}  // namespace
}  // namespace tomato::contact
