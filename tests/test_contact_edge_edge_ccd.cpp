// The edge–edge CCD (src/contact/edge_edge_ccd.h) against an exact rational oracle
// (exact_edge_oracle.h) on random and degenerate query sets: parallel edges, shared end
// points, contacts exactly at t = 0 or t = 1, no motion. Zero false negatives on every
// set; the false positives are counted and printed (docs/contact.md records them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "contact/edge_edge_ccd.h"
#include "contact/segment_distance.h"
#include "exact_edge_oracle.h"

namespace tomato::contact {
namespace {

class Generator {
  public:
    explicit Generator(std::uint64_t seed) : rng_(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
    // A multiple of 2^-bits: sums of a few of these are exact in doubles.
    static double dyadic(double x, int bits) {
        return std::ldexp(std::round(std::ldexp(x, bits)), -bits);
    }
    Vec3 vec(double lo, double hi, int bits = 24) {
        return {dyadic(uniform(lo, hi), bits), dyadic(uniform(lo, hi), bits),
                dyadic(uniform(lo, hi), bits)};
    }

  private:
    std::mt19937_64 rng_;
};

// Start positions from positions at time t and displacements over the step.
EdgeEdgeMotion fromPositionsAt(double t, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                               const Vec3& da, const Vec3& db, const Vec3& dc, const Vec3& dd) {
    const Vec3 a0 = a - t * da, b0 = b - t * db, c0 = c - t * dc, d0 = d - t * dd;
    return {a0, b0, c0, d0, a0 + da, b0 + db, c0 + dc, d0 + dd};
}

struct SetResult {
    long queries = 0, hits = 0, touching = 0, false_negatives = 0, false_positives = 0;
};

SetResult runSet(const std::string& name, const std::vector<EdgeEdgeMotion>& queries, double eps) {
    SetResult r;
    CcdSettings settings;
    settings.eps = eps;
    for (const EdgeEdgeMotion& m : queries) {
        ++r.queries;
        EdgeEdgeHit hit;
        const bool h = edgeEdgeCcd(m, settings, &hit);
        const bool truth = exact::touches(m);
        r.touching += truth;
        if (h) {
            ++r.hits;
            EXPECT_GE(hit.t, 0);
            EXPECT_LE(hit.t, 1);
            EXPECT_GE(hit.s, 0);
            EXPECT_LE(hit.s, 1);
            EXPECT_GE(hit.u, 0);
            EXPECT_LE(hit.u, 1);
            r.false_positives += !truth;
        } else if (truth) {
            ++r.false_negatives;
            if (r.false_negatives <= 3)
                ADD_FAILURE() << name << ": missed contact: a0 " << m.a0.transpose() << " b0 "
                              << m.b0.transpose() << " c0 " << m.c0.transpose() << " d0 "
                              << m.d0.transpose() << " a1 " << m.a1.transpose() << " b1 "
                              << m.b1.transpose() << " c1 " << m.c1.transpose() << " d1 "
                              << m.d1.transpose();
        }
    }
    std::printf(
        "%-14s eps %-6g queries %6ld hits %6ld touching %6ld false negatives %ld, false "
        "positives %ld (%.3g %% of queries)\n",
        name.c_str(), eps, r.queries, r.hits, r.touching, r.false_negatives, r.false_positives,
        100.0 * double(r.false_positives) / double(r.queries));
    EXPECT_EQ(r.false_negatives, 0) << name;
    return r;
}

std::vector<EdgeEdgeMotion> randomSet(Generator& g, int n) {
    std::vector<EdgeEdgeMotion> qs;
    for (int i = 0; i < n; ++i) {
        const Vec3 a = g.vec(0, 1), b = g.vec(0, 1), c = g.vec(0, 1), d = g.vec(0, 1);
        qs.push_back(fromPositionsAt(0, a, b, c, d, g.vec(-0.5, 0.5), g.vec(-0.5, 0.5),
                                     g.vec(-0.5, 0.5), g.vec(-0.5, 0.5)));
    }
    return qs;
}

// The edges cross (or nearly: parameters a little outside [0, 1], or a small offset
// along their common normal) at time t; t_choice < 0 draws t at random.
std::vector<EdgeEdgeMotion> crossingSet(Generator& g, int n, double t_choice, double motion) {
    std::vector<EdgeEdgeMotion> qs;
    for (int i = 0; i < n; ++i) {
        const double t = t_choice >= 0 ? t_choice : Generator::dyadic(g.uniform(0, 1), 8);
        const Vec3 x = g.vec(0, 1), dir1 = g.vec(-1, 1, 8), dir2 = g.vec(-1, 1, 8);
        const double s = Generator::dyadic(g.uniform(-0.02, 1.02), 8);
        const double u = Generator::dyadic(g.uniform(-0.02, 1.02), 8);
        Vec3 a = x - s * dir1, b = a + dir1, c = x - u * dir2, d = c + dir2;
        const int kind = g.pick(3);
        if (kind > 0) {
            const Vec3 normal = dir1.cross(dir2).normalized();
            const double off = std::pow(10.0, g.uniform(-15, -3)) * (kind == 1 ? 1 : -1);
            c += off * normal, d += off * normal;
        }
        qs.push_back(fromPositionsAt(t, a, b, c, d, motion * g.vec(-1, 1), motion * g.vec(-1, 1),
                                     motion * g.vec(-1, 1), motion * g.vec(-1, 1)));
    }
    return qs;
}

// Exactly parallel edges (d - c = k (b - a) with k a power of two), apart or collinear
// and overlapping at time t, either translating (parallel all along) or moving freely.
std::vector<EdgeEdgeMotion> parallelSet(Generator& g, int n) {
    std::vector<EdgeEdgeMotion> qs;
    for (int i = 0; i < n; ++i) {
        const double t = Generator::dyadic(g.uniform(0, 1), 6);
        const Vec3 a = g.vec(0, 1), dir = g.vec(-1, 1, 8);
        const double k = g.pick(2) ? 1.0 : -0.5;
        const double shift = Generator::dyadic(g.uniform(-1.5, 1.5), 8);
        const int kind = g.pick(3);
        Vec3 offset = Vec3::Zero();  // collinear
        if (kind == 1) offset = 1e-9 * dir.unitOrthogonal();
        if (kind == 2) offset = g.vec(-0.1, 0.1);
        const Vec3 b = a + dir, c = a + shift * dir + offset, d = c + k * dir;
        const Vec3 common = g.vec(-0.5, 0.5);
        if (g.pick(2)) {
            qs.push_back(fromPositionsAt(t, a, b, c, d, common, common, common, common));
        } else {
            const Vec3 dc = common + g.vec(-0.2, 0.2);
            qs.push_back(fromPositionsAt(t, a, b, c, d, common, common, dc, dc + g.vec(-0.1, 0.1)));
        }
    }
    return qs;
}

// The two edges share an end point (adjacent edges of a mesh): touching at every time.
std::vector<EdgeEdgeMotion> sharedEndpointSet(Generator& g, int n) {
    std::vector<EdgeEdgeMotion> qs;
    for (int i = 0; i < n; ++i) {
        const Vec3 a = g.vec(0, 1), b = g.vec(0, 1), d = g.vec(0, 1);
        const Vec3 da = g.vec(-0.5, 0.5), db = g.vec(-0.5, 0.5), dd = g.vec(-0.5, 0.5);
        if (g.pick(2))
            qs.push_back(fromPositionsAt(0, a, b, a, d, da, db, da, dd));  // c = a
        else
            qs.push_back(fromPositionsAt(0, a, b, d, b, da, db, dd, db));  // d = b
    }
    return qs;
}

// Nothing moves: crossing (in one plane), near-crossing or apart.
std::vector<EdgeEdgeMotion> staticSet(Generator& g, int n) {
    std::vector<EdgeEdgeMotion> qs = crossingSet(g, n, 0, 0);
    for (int i = 0; i < n / 2; ++i) {
        const Vec3 a = g.vec(0, 1), b = g.vec(0, 1), c = g.vec(0, 1), d = g.vec(0, 1);
        qs.push_back({a, b, c, d, a, b, c, d});
    }
    return qs;
}

TEST(EdgeOracle, HandCases) {
    const Vec3 z = Vec3::Zero();
    // Crossing edges in the plane y = 0 at t = 1/2: one moves down through the other.
    EdgeEdgeMotion cross = fromPositionsAt(0.5, {-1, 0, 0}, {1, 0, 0}, {0, 0, -1}, {0, 0, 1}, z, z,
                                           {0, -1, 0}, {0, -1, 0});
    EXPECT_TRUE(exact::touches(cross));
    // The same one just too short to reach: the x edge ends at x = -0.25.
    EdgeEdgeMotion short_edge = cross;
    short_edge.b0 = short_edge.b1 = {-0.25, 0, 0};
    EXPECT_FALSE(exact::touches(short_edge));
    // Parallel, apart, not moving: no contact; collinear overlapping: contact.
    EXPECT_FALSE(exact::touches(EdgeEdgeMotion{
        {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
    EXPECT_TRUE(exact::touches(EdgeEdgeMotion{{0, 0, 0},
                                              {1, 0, 0},
                                              {0.5, 0, 0},
                                              {2, 0, 0},
                                              {0, 0, 0},
                                              {1, 0, 0},
                                              {0.5, 0, 0},
                                              {2, 0, 0}}));
    // Collinear, end to end at t = 1 exactly.
    EXPECT_TRUE(exact::touches(fromPositionsAt(1, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}, z, z,
                                               {-1, 0, 0}, {-1, 0, 0})));
    // Both the float test and the oracle on the crossing.
    CcdSettings settings;
    EdgeEdgeHit hit;
    ASSERT_TRUE(edgeEdgeCcd(cross, settings, &hit));
    EXPECT_NEAR(hit.t, 0.5, 1e-5);
    EXPECT_NEAR(hit.s, 0.5, 1e-5);
    EXPECT_NEAR(hit.u, 0.5, 1e-5);
    EXPECT_FALSE(edgeEdgeCcd(short_edge, settings, &hit));
}

TEST(SegmentDistance, MatchesSampledMinimum) {
    Generator g(7);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p = g.vec(0, 1), q = i % 5 == 0 ? p + 1e-9 * g.vec(-1, 1) : g.vec(0, 1);
        const Vec3 a = g.vec(0, 1), b = i % 7 == 0 ? a + (q - p) : g.vec(0, 1);
        const SegmentPoints sp = closestSegmentPoints(p, q, a, b);
        Real best = 1e300;
        for (int k = 0; k <= 40; ++k)
            for (int l = 0; l <= 40; ++l) {
                const Vec3 x = p + (k / 40.0) * (q - p), y = a + (l / 40.0) * (b - a);
                best = std::min(best, (x - y).norm());
            }
        EXPECT_LE(std::sqrt(sp.squaredDistance()), best + 1e-12);
        // The sampled minimum is within one sample spacing of the true one.
        EXPECT_GE(std::sqrt(sp.squaredDistance()),
                  best - ((q - p).norm() + (b - a).norm()) / 40 - 1e-12);
    }
}

TEST(EdgeEdgeCcd, NoFalseNegativesAgainstExactArithmetic) {
    Generator g(19);
    long false_positives = 0, queries = 0;
    for (double eps : {1e-6, 0.0}) {
        for (const auto& [name, set] :
             std::vector<std::pair<std::string, std::vector<EdgeEdgeMotion>>>{
                 {"random", randomSet(g, 2000)},
                 {"crossing", crossingSet(g, 1500, -1, 0.3)},
                 {"crossing t=0", crossingSet(g, 400, 0, 0.3)},
                 {"crossing t=1", crossingSet(g, 400, 1, 0.3)},
                 {"parallel", parallelSet(g, 600)},
                 {"shared end", sharedEndpointSet(g, 200)},
                 {"no motion", staticSet(g, 400)}}) {
            const SetResult r = runSet(name, set, eps);
            false_positives += r.false_positives, queries += r.queries;
            if (name == "shared end") {
                EXPECT_EQ(r.hits, r.queries);
            }
        }
    }
    std::printf("edge-edge: %ld false positives in %ld queries\n", false_positives, queries);
}

}  // namespace
}  // namespace tomato::contact
