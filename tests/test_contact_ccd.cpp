// The vertex–face CCD (src/contact/ccd.h) against an exact rational oracle
// (exact_ccd_oracle.h) on random and degenerate query sets: zero false negatives on
// every set; the false positives are counted and printed (docs/contact.md records them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "contact/ccd.h"
#include "contact/point_triangle.h"
#include "exact_ccd_oracle.h"

namespace tomato::contact {
namespace {

class Generator {
  public:
    explicit Generator(std::uint64_t seed) : rng_(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    Vec3 vec(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
    bool coin() { return pick(2) == 1; }
    // A multiple of 2^-bits: sums and halvings of a few of these are exact in doubles.
    static double dyadic(double x, int bits) {
        return std::ldexp(std::round(std::ldexp(x, bits)), -bits);
    }
    Vec3 dyadicVec(double lo, double hi, int bits) {
        const Vec3 v = vec(lo, hi);
        return {dyadic(v.x(), bits), dyadic(v.y(), bits), dyadic(v.z(), bits)};
    }

  private:
    std::mt19937_64 rng_;
};

VertexFaceMotion fromStartAndDisplacement(const Vec3& p, const Vec3& a, const Vec3& b,
                                          const Vec3& c, const Vec3& dp, const Vec3& da,
                                          const Vec3& db, const Vec3& dc) {
    return {p, a, b, c, p + dp, a + da, b + db, c + dc};
}

// A point of the triangle (or its plane) at time t of a motion whose triangle is given:
// the start positions of the point follow from its velocity.
VertexFaceMotion throughPointAt(const Vec3& a0, const Vec3& b0, const Vec3& c0, const Vec3& da,
                                const Vec3& db, const Vec3& dc, double t, const Vec3& target,
                                const Vec3& dp) {
    const Vec3 p0 = target - t * dp;
    return {p0, a0, b0, c0, p0 + dp, a0 + da, b0 + db, c0 + dc};
}

struct SetResult {
    long queries = 0, hits = 0, touching = 0, false_negatives = 0, false_positives = 0;
    long checked_hits = 0;  // hits the oracle looked at (all, or a sample)
};

// Runs the float test on every query and the oracle on every miss (a false negative is a
// miss the oracle says touches) and on every `hit_stride`-th hit (false positives).
SetResult runSet(const std::string& name, const std::vector<VertexFaceMotion>& queries, double eps,
                 int hit_stride) {
    SetResult r;
    CcdSettings settings;
    settings.eps = eps;
    for (const VertexFaceMotion& m : queries) {
        ++r.queries;
        VertexFaceHit hit;
        const bool h = vertexFaceCcd(m, settings, &hit);
        if (h) {
            ++r.hits;
            EXPECT_GE(hit.t, 0);
            EXPECT_LE(hit.t, 1);
            EXPECT_NEAR(hit.u + hit.v + hit.w, 1, 1e-12);
            if (r.hits % hit_stride != 0) continue;
            ++r.checked_hits;
            const bool truth = exact::touches(m);
            r.touching += truth;
            r.false_positives += !truth;
        } else {
            const bool truth = exact::touches(m);
            r.touching += truth;
            if (truth) {
                ++r.false_negatives;
                if (r.false_negatives <= 3) {
                    ADD_FAILURE() << name << ": missed contact: p0 " << m.p0.transpose() << " a0 "
                                  << m.a0.transpose() << " b0 " << m.b0.transpose() << " c0 "
                                  << m.c0.transpose() << " p1 " << m.p1.transpose() << " a1 "
                                  << m.a1.transpose() << " b1 " << m.b1.transpose() << " c1 "
                                  << m.c1.transpose();
                }
            }
        }
    }
    std::printf(
        "%-12s eps %-6g queries %7ld hits %7ld touching %7ld false negatives %ld, false "
        "positives %ld of %ld hits checked (%.3g %% of queries)\n",
        name.c_str(), eps, r.queries, r.hits, r.touching, r.false_negatives, r.false_positives,
        r.checked_hits,
        r.checked_hits ? 100.0 * r.false_positives * (double(r.hits) / r.checked_hits) / r.queries
                       : 0.0);
    EXPECT_EQ(r.false_negatives, 0) << name;
    return r;
}

std::vector<VertexFaceMotion> randomSet(Generator& g, int n, double scale, const Vec3& offset) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        auto at = [&] { return Vec3(offset + scale * g.vec(0, 1)); };
        auto move = [&] { return Vec3(scale * g.vec(-0.5, 0.5)); };
        const Vec3 p = at(), a = at(), b = at(), c = at();
        qs.push_back(fromStartAndDisplacement(p, a, b, c, move(), move(), move(), move()));
    }
    return qs;
}

// The point passes at time t* through a point of the triangle's plane near the triangle
// (barycentric coordinates a little outside [0, 1] too), or just off the plane.
std::vector<VertexFaceMotion> nearContactSet(Generator& g, int n, double scale,
                                             const Vec3& offset) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        const Vec3 a0 = offset + scale * g.vec(0, 1), b0 = offset + scale * g.vec(0, 1),
                   c0 = offset + scale * g.vec(0, 1);
        const double motion = g.coin() ? 0.0 : 0.3;
        const Vec3 da = scale * motion * g.vec(-1, 1), db = scale * motion * g.vec(-1, 1),
                   dc = scale * motion * g.vec(-1, 1);
        const double t = g.uniform(0, 1);
        const Vec3 at = a0 + t * da, bt = b0 + t * db, ct = c0 + t * dc;
        const double u = g.uniform(-0.02, 1.02), v = g.uniform(-0.02, 1.02 - std::max(0.0, u));
        Vec3 target = at + u * (bt - at) + v * (ct - at);
        const Vec3 normal = (bt - at).cross(ct - at).normalized();
        const int kind = g.pick(3);
        if (kind == 1) target += std::pow(10.0, g.uniform(-15, -3)) * scale * normal;
        if (kind == 2) target -= std::pow(10.0, g.uniform(-15, -3)) * scale * normal;
        qs.push_back(throughPointAt(a0, b0, c0, da, db, dc, t, target, scale * g.vec(-1, 1)));
    }
    return qs;
}

// All eight points in one axis-aligned plane: f vanishes identically.
std::vector<VertexFaceMotion> coplanarSet(Generator& g, int n) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        const int axis = g.pick(3);
        const double level = g.uniform(-1, 1);
        auto flat = [&](Vec3 x) {
            x[axis] = level;
            return x;
        };
        const Vec3 a = flat(g.vec(0, 1)), b = flat(g.vec(0, 1)), c = flat(g.vec(0, 1));
        const double motion = g.coin() ? 0.0 : 0.2;
        const Vec3 a1 = flat(a + motion * g.vec(-1, 1)), b1 = flat(b + motion * g.vec(-1, 1)),
                   c1 = flat(c + motion * g.vec(-1, 1));
        const Vec3 p0 = flat(g.vec(-0.5, 1.5)), p1 = flat(g.vec(-0.5, 1.5));
        qs.push_back({p0, a, b, c, p1, a1, b1, c1});
    }
    return qs;
}

// The point meets an edge or a vertex exactly at a dyadic time (all numbers dyadic, so
// the contact is exact in doubles), or misses it by one unit in the last place.
std::vector<VertexFaceMotion> edgeVertexSet(Generator& g, int n) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        const Vec3 a0 = g.dyadicVec(0, 1, 10), b0 = g.dyadicVec(0, 1, 10),
                   c0 = g.dyadicVec(0, 1, 10);
        const bool moving = g.coin();
        const Vec3 da = moving ? g.dyadicVec(-0.25, 0.25, 10) : Vec3::Zero();
        const Vec3 db = moving ? g.dyadicVec(-0.25, 0.25, 10) : Vec3::Zero();
        const Vec3 dc = moving ? g.dyadicVec(-0.25, 0.25, 10) : Vec3::Zero();
        const double t = g.pick(5) * 0.25;  // 0, 1/4, ..., 1
        const Vec3 corner[3] = {a0 + t * da, b0 + t * db, c0 + t * dc};
        const int e = g.pick(3);
        const double s = g.coin() ? 0.0 : g.pick(9) / 8.0;  // a vertex, or a point of the edge
        const Vec3 target = corner[e] + s * (corner[(e + 1) % 3] - corner[e]);
        const Vec3 dp = g.dyadicVec(-1, 1, 10);
        VertexFaceMotion m = throughPointAt(a0, b0, c0, da, db, dc, t, target, dp);
        if (g.pick(4) == 0) {
            const int k = g.pick(3);
            m.p0[k] = std::nextafter(m.p0[k], g.coin() ? 2.0 : -2.0);
            if (g.coin()) m.p1[k] = std::nextafter(m.p1[k], g.coin() ? 2.0 : -2.0);
        }
        qs.push_back(m);
    }
    return qs;
}

// The point moves parallel to a static or translating triangle's plane: at a small
// height, exactly in it, or the four points move together.
std::vector<VertexFaceMotion> parallelSet(Generator& g, int n) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        const double z = g.dyadic(g.uniform(-1, 1), 12);
        const Vec3 a(g.uniform(0, 1), g.uniform(0, 1), z), b(g.uniform(0, 1), g.uniform(0, 1), z),
            c(g.uniform(0, 1), g.uniform(0, 1), z);
        const int kind = g.pick(4);
        const double heights[4] = {0.0, 1e-12, -1e-300, std::pow(10.0, g.uniform(-10, -1))};
        const Vec3 p0(g.uniform(-0.5, 1.5), g.uniform(-0.5, 1.5), z + heights[kind]);
        Vec3 dp(g.uniform(-1, 1), g.uniform(-1, 1), 0);
        Vec3 dt(g.uniform(-0.2, 0.2), g.uniform(-0.2, 0.2), 0);
        if (g.pick(3) == 0) dt = dp;  // moving together
        if (g.pick(3) == 0) dt.setZero();
        qs.push_back(fromStartAndDisplacement(p0, a, b, c, dp, dt, dt, dt));
    }
    return qs;
}

// Nothing moves: a point in the triangle (dyadic barycentric), on an edge, at a vertex,
// or just off.
std::vector<VertexFaceMotion> staticSet(Generator& g, int n) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        const Vec3 a = g.dyadicVec(0, 1, 8), b = g.dyadicVec(0, 1, 8), c = g.dyadicVec(0, 1, 8);
        const int wu = g.pick(5), wv = g.pick(5 - wu);  // weights k/4
        Vec3 p = a + (wu / 4.0) * (b - a) + (wv / 4.0) * (c - a);
        if (g.coin()) {
            const int k = g.pick(3);
            p[k] = std::nextafter(p[k], g.coin() ? 2.0 : -2.0);
        }
        qs.push_back({p, a, b, c, p, a, b, c});
    }
    return qs;
}

// Contact exactly at t = 0 (the point starts on the triangle) or at t = 1 (ends on it).
std::vector<VertexFaceMotion> endpointSet(Generator& g, int n) {
    std::vector<VertexFaceMotion> qs;
    for (int i = 0; i < n; ++i) {
        const Vec3 a0 = g.dyadicVec(0, 1, 8), b0 = g.dyadicVec(0, 1, 8), c0 = g.dyadicVec(0, 1, 8);
        const Vec3 a1 = a0 + g.dyadicVec(-0.25, 0.25, 8), b1 = b0 + g.dyadicVec(-0.25, 0.25, 8),
                   c1 = c0 + g.dyadicVec(-0.25, 0.25, 8);
        const int wu = g.pick(5), wv = g.pick(5 - wu);
        const bool at_start = g.coin();
        const Vec3& a = at_start ? a0 : a1;
        const Vec3& b = at_start ? b0 : b1;
        const Vec3& c = at_start ? c0 : c1;
        const Vec3 on = a + (wu / 4.0) * (b - a) + (wv / 4.0) * (c - a);
        const Vec3 other = on + g.vec(-0.5, 0.5);
        VertexFaceMotion m = at_start ? VertexFaceMotion{on, a0, b0, c0, other, a1, b1, c1}
                                      : VertexFaceMotion{other, a0, b0, c0, on, a1, b1, c1};
        qs.push_back(m);
    }
    return qs;
}

// The oracle itself: hand cases, and its integer fast path against its general rational
// procedure wherever the fast path decides.
TEST(ExactOracle, HandCases) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    auto still = [&](const Vec3& p) { return VertexFaceMotion{p, a, b, c, p, a, b, c}; };
    EXPECT_TRUE(exact::touches(still({0.25, 0.25, 0})));
    EXPECT_TRUE(exact::touches(still({0.5, 0.5, 0})));  // on the hypotenuse
    EXPECT_TRUE(exact::touches(still({0, 0, 0})));      // a vertex
    EXPECT_FALSE(exact::touches(still({0.5, std::nextafter(0.5, 1.0), 0})));
    EXPECT_FALSE(exact::touches(still({0.25, 0.25, 1e-300})));
    // Falling through the interior, and past the hypotenuse by one ulp.
    EXPECT_TRUE(exact::touches({{0.25, 0.25, 1}, a, b, c, {0.25, 0.25, -1}, a, b, c}));
    const double y = std::nextafter(0.5, 1.0);
    EXPECT_FALSE(exact::touches({{0.5, y, 1}, a, b, c, {0.5, y, -1}, a, b, c}));
    // Touching at t = 1 only, and a triangle sweeping over a still point.
    EXPECT_TRUE(exact::touches({{0.25, 0.25, 1}, a, b, c, {0.25, 0.25, 0}, a, b, c}));
    const Vec3 up(0, 0, 2);
    EXPECT_TRUE(exact::touches({{0.2, 0.2, 1}, a, b, c, {0.2, 0.2, 1}, a + up, b + up, c + up}));
    EXPECT_FALSE(exact::touches({{0.6, 0.6, 1}, a, b, c, {0.6, 0.6, 1}, a + up, b + up, c + up}));
    // Coplanar: the point slides into the triangle, or past it.
    EXPECT_TRUE(exact::touches({{-1, 0.25, 0}, a, b, c, {0.1, 0.25, 0}, a, b, c}));
    EXPECT_FALSE(exact::touches({{-1, 0.25, 0}, a, b, c, {-0.1, 0.25, 0}, a, b, c}));
}

TEST(ExactOracle, FastPathAgreesWithRationalProcedure) {
    Generator g(7);
    std::vector<VertexFaceMotion> qs = nearContactSet(g, 1500, 1, Vec3::Zero());
    for (const VertexFaceMotion& m : randomSet(g, 1500, 1, Vec3::Zero())) qs.push_back(m);
    for (const VertexFaceMotion& m : edgeVertexSet(g, 500)) qs.push_back(m);
    int decided = 0;
    for (const VertexFaceMotion& m : qs) {
        exact::IntegerOracle fast(m);
        const auto answer = fast.decide();
        if (answer == exact::IntegerOracle::kUndecided) continue;
        ++decided;
        exact::Oracle general(m);
        ASSERT_EQ(answer == exact::IntegerOracle::kYes, general.touches())
            << "p0 " << m.p0.transpose() << " p1 " << m.p1.transpose();
    }
    EXPECT_GT(decided, 2000);
}

TEST(VertexFaceCcd, NoFalseNegativesAgainstExactArithmetic) {
    Generator g(20261218);
    long fn = 0;
    for (double eps : {0.0, 1e-6}) {
        fn += runSet("random", randomSet(g, 100000, 1, Vec3::Zero()), eps, 50).false_negatives;
        fn += runSet("near", nearContactSet(g, 60000, 1, Vec3::Zero()), eps, 5).false_negatives;
        fn += runSet("coplanar", coplanarSet(g, 10000), eps, 1).false_negatives;
        fn += runSet("edge_vertex", edgeVertexSet(g, 10000), eps, 1).false_negatives;
        fn += runSet("parallel", parallelSet(g, 10000), eps, 1).false_negatives;
        fn += runSet("static", staticSet(g, 5000), eps, 1).false_negatives;
        fn += runSet("endpoints", endpointSet(g, 10000), eps, 1).false_negatives;
        fn += runSet("random_1e3", randomSet(g, 20000, 1e3, Vec3::Zero()), eps, 20).false_negatives;
        fn +=
            runSet("near_1e3", nearContactSet(g, 10000, 1e3, Vec3::Zero()), eps, 5).false_negatives;
        fn += runSet("near_1e-3", nearContactSet(g, 10000, 1e-3, Vec3::Zero()), eps, 5)
                  .false_negatives;
        fn += runSet("near_at_1e3", nearContactSet(g, 10000, 1, Vec3::Constant(1e3)), eps, 5)
                  .false_negatives;
    }
    EXPECT_EQ(fn, 0);
}

}  // namespace
}  // namespace tomato::contact
