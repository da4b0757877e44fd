#include "harness/bench_contact.h"

#include <time.h>

#include <cmath>
#include <random>
#include <vector>

#include "contact/ccd.h"
#include "harness/plain_cubic_ccd.h"

namespace tomato::bench {

namespace {

using contact::VertexFaceMotion;

struct QuerySet {
    std::string name;
    std::vector<VertexFaceMotion> queries;
    std::vector<char> must_hit;
};

// Points and corners in the unit cube, each moving by up to half of it.
QuerySet randomSet(long n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> at(0, 1), move(-0.5, 0.5);
    auto vec = [&](auto& d) { return Vec3(d(rng), d(rng), d(rng)); };
    QuerySet s{"random", {}, {}};
    for (long i = 0; i < n; ++i) {
        const Vec3 p = vec(at), a = vec(at), b = vec(at), c = vec(at);
        s.queries.push_back(
            {p, a, b, c, p + vec(move), a + vec(move), b + vec(move), c + vec(move)});
        s.must_hit.push_back(0);
    }
    return s;
}

// The point reaches the triangle's plane at a random time: half of the queries well
// inside the triangle (must hit), a quarter within 1e-12 .. 1e-3 of an edge on either
// side, a quarter just above or below the plane (1e-12 .. 1e-3) over the triangle,
// moving nearly parallel to it (grazing). The triangle is still in half of them.
QuerySet nearContactSet(long n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
    auto vec = [&] { return Vec3(unit(rng), unit(rng), unit(rng)); };
    auto svec = [&] { return Vec3(sym(rng), sym(rng), sym(rng)); };
    QuerySet s{"near_contact", {}, {}};
    for (long i = 0; i < n; ++i) {
        const Vec3 a0 = vec(), b0 = vec(), c0 = vec();
        const double motion = i % 2 ? 0.3 : 0.0;
        const Vec3 da = motion * svec(), db = motion * svec(), dc = motion * svec();
        const double t = unit(rng);
        const Vec3 at = a0 + t * da, bt = b0 + t * db, ct = c0 + t * dc;
        const Vec3 normal = (bt - at).cross(ct - at).normalized();
        const int kind = i % 4 < 2 ? 0 : (i % 4 == 2 ? 1 : 2);
        double u = 0, v = 0;
        Vec3 dp = svec();
        Vec3 target;
        const double tiny = std::pow(10.0, -12 + 9 * unit(rng)) * (unit(rng) < 0.5 ? -1 : 1);
        if (kind == 0) {
            u = 0.1 + 0.8 * unit(rng), v = (0.9 - u) * unit(rng) + 0.05;
            if (u + v > 0.95) v = 0.95 - u;
            target = at + u * (bt - at) + v * (ct - at);
            // Keep a clear crossing: at least a tenth of the speed across the plane.
            const Vec3 rel = dp - (da + db + dc) / 3;
            if (std::abs(rel.normalized().dot(normal)) < 0.1) dp += normal;
        } else if (kind == 1) {
            u = unit(rng), v = tiny;  // near edge a-b (on either side)
            target = at + u * (bt - at) + v * (ct - at);
        } else {
            u = 0.1 + 0.8 * unit(rng), v = (0.9 - u) * unit(rng);
            target = at + u * (bt - at) + v * (ct - at) + tiny * normal;
            dp -= dp.dot(normal) * normal;  // along the plane (the triangle's motion aside)
            dp += 1e-6 * unit(rng) * normal;
        }
        const Vec3 p0 = target - t * dp;
        s.queries.push_back({p0, a0, b0, c0, p0 + dp, a0 + da, b0 + db, c0 + dc});
        s.must_hit.push_back(kind == 0);
    }
    return s;
}

// CPU time of this thread: robust on a machine shared with other work.
double threadSeconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

template <class Test>
double bestNsPerQuery(const QuerySet& s, Test&& test, long* hits, long* misses_of_must) {
    double best = 1e300;
    for (int pass = 0; pass < 3; ++pass) {
        long h = 0, miss = 0;
        const double start = threadSeconds();
        for (std::size_t k = 0; k < s.queries.size(); ++k) {
            const bool hit = test(s.queries[k]);
            h += hit;
            miss += !hit && s.must_hit[k];
        }
        const double sec = threadSeconds() - start;
        best = std::min(best, sec);
        *hits = h, *misses_of_must = miss;
    }
    return best * 1e9 / static_cast<double>(s.queries.size());
}

}  // namespace

nlohmann::json benchContact(const BenchContactOptions& o) {
    const long n = o.quick ? 20000 : o.queries;
    std::mt19937_64 rng(2026);
    std::vector<QuerySet> sets;
    sets.push_back(randomSet(n, rng));
    sets.push_back(nearContactSet(n, rng));
    nlohmann::json rows = nlohmann::json::array();
    const contact::CcdSettings settings;
    for (const QuerySet& s : sets) {
        if (o.progress)
            o.progress("ccd " + s.name + " " + countLabel(n), static_cast<int>(sets.size()));
        long must = 0;
        for (char m : s.must_hit) must += m;
        long hits = 0, fn = 0, base_hits = 0, base_fn = 0;
        const double ns = bestNsPerQuery(
            s,
            [&](const VertexFaceMotion& m) { return contact::vertexFaceCcd(m, settings, nullptr); },
            &hits, &fn);
        const double base_ns = bestNsPerQuery(
            s,
            [&](const VertexFaceMotion& m) {
                Real toi;
                return plainCubicCcd(m, settings.eps, &toi);
            },
            &base_hits, &base_fn);
        rows.push_back({{"set", s.name},
                        {"queries", n},
                        {"ns_per_query", ns},
                        {"hits", hits},
                        {"must_hit", must},
                        {"false_negatives", fn},
                        {"baseline",
                         {{"name", "plain_cubic"},
                          {"ns_per_query", base_ns},
                          {"hits", base_hits},
                          {"false_negatives", base_fn}}},
                        {"ratio_to_baseline", ns / base_ns}});
    }
    return {{"threads", 1}, {"ccd", rows}};
}

}  // namespace tomato::bench
