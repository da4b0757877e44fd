#include "harness/bench_surface.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "surface/surface_extractor.h"

#ifdef TOMATO_HAVE_OPENVDB
#include <openvdb/openvdb.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/global_control.h>
#endif

namespace tomato::bench {

namespace {

constexpr Real kSpacing = 0.0125, kRadius = 0.025;  // scenes/dam_break.tomato

// The settled dam break of about n particles: 4a x a/2 x a, a = s (n / 2)^(1/3).
Vec3Array settledDamBreak(int n) {
    const Real a = kSpacing * std::cbrt(n / 2.0);
    const int nx = std::max(1, int(std::lround(4 * a / kSpacing))),
              ny = std::max(1, int(std::lround(a / 2 / kSpacing))),
              nz = std::max(1, int(std::lround(a / kSpacing)));
    Rng rng(42);
    Vec3Array x;
    x.reserve(std::size_t(nx) * ny * nz);
    const Real j = 0.05 * kSpacing;  // at rest, the particles are not on a perfect lattice
    for (int k = 0; k < nz; ++k)
        for (int y = 0; y < ny; ++y)
            for (int i = 0; i < nx; ++i)
                x.push_back(Vec3((i + 0.5) * kSpacing, (y + 0.5) * kSpacing, (k + 0.5) * kSpacing) +
                            rng.uniformVec(Vec3::Constant(-j), Vec3::Constant(j)));
    return x;
}

struct Membrane {
    Vec3Array x;
    std::vector<spatial::TriangleIndices> tris;
};

// A 64 x 64 cloth grid across the liquid's footprint at a quarter of its depth.
Membrane membraneThrough(const Vec3Array& liquid) {
    AABB box;
    for (const Vec3& p : liquid) box.expand(p);
    Membrane m;
    const int n = 64;
    const Real y = box.min.y() + 0.25 * (box.max.y() - box.min.y());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.x.push_back(Vec3(box.min.x() - kRadius + (box.size().x() + 2 * kRadius) * i / n, y,
                               box.min.z() - kRadius + (box.size().z() + 2 * kRadius) * j / n));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            m.tris.push_back({a, a + 1, a + n + 1});
            m.tris.push_back({a + 1, a + n + 2, a + n + 1});
        }
    return m;
}

struct Result {
    double seconds = 0;
    long long triangles = 0, samples = 0;
    std::size_t peak_bytes = 0;
};

template <class F>
double bestOf(int repeats, F&& run) {
    run();  // warm-up: buffers sized, pages touched
    double best = 1e300;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        run();
        best = std::min(
            best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

Result runOurs(const Vec3Array& x, Real voxel, const std::string& method, const Membrane& membrane,
               int repeats) {
    surface::SurfaceSettings s;
    s.voxel = voxel;
    s.support = kRadius;
    s.spacing = kSpacing;
    s.visibility = method == "hash_visibility";
    s.evaluation =
        method == "naive" ? surface::Evaluation::Naive : surface::Evaluation::SharedLists;
    spatial::HierarchicalHash hash;
    surface::SurfaceExtractor ex(s);
    surface::SurfaceMesh mesh;
    std::vector<surface::TriangleView> membranes;
    if (s.visibility) membranes.push_back({&membrane.x, &membrane.tris});
    Result r;
    r.seconds = bestOf(repeats, [&] { ex.extract(hash, x, membranes, mesh); });
    r.triangles = ex.stats().triangles;
    r.samples = ex.stats().samples_evaluated;
    r.peak_bytes = ex.stats().peak_bytes;
    return r;
}

#ifdef TOMATO_HAVE_OPENVDB
struct VdbParticles {
    using PosType = openvdb::Vec3R;
    const Vec3Array& x;
    Real radius;
    std::size_t size() const { return x.size(); }
    void getPos(std::size_t n, openvdb::Vec3R& p) const {
        p = openvdb::Vec3R(x[n].x(), x[n].y(), x[n].z());
    }
    void getPosRad(std::size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
        getPos(n, p);
        r = radius;
    }
};

Result runOpenVdb(const Vec3Array& x, Real voxel, int threads, int repeats) {
    openvdb::initialize();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    // The Zhu-Bridson radius, but at least 1.5 voxels: OpenVDB makes no surface from
    // smaller spheres.
    const Real radius = std::max(
        surface::calibrateField(surface::FieldKind::ZhuBridson, kRadius, kSpacing).particle_radius,
        1.5 * voxel);
    const VdbParticles particles{x, radius};
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    std::size_t grid_bytes = 0;
    Result r;
    r.seconds = bestOf(repeats, [&] {
        openvdb::FloatGrid::Ptr grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0);
        openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
        raster.rasterizeSpheres(particles);
        raster.finalize(true);
        points.clear(), tris.clear(), quads.clear();
        openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0);
        grid_bytes = grid->memUsage();
    });
    r.triangles = (long long)(tris.size() + 2 * quads.size());
    r.samples = 0;
    r.peak_bytes = grid_bytes + points.capacity() * sizeof(openvdb::Vec3s) +
                   tris.capacity() * sizeof(openvdb::Vec3I) +
                   quads.capacity() * sizeof(openvdb::Vec4I);
    return r;
}
#endif

}  // namespace

nlohmann::json benchSurface(const BenchSurfaceOptions& o) {
    std::vector<int> sizes = o.sizes;
    if (sizes.empty()) sizes = o.quick ? std::vector<int>{5000} : std::vector<int>{100000};
    if (o.large && o.sizes.empty()) sizes.push_back(1000000);
    std::vector<int> threads = o.threads.empty() ? std::vector<int>{1, 2} : o.threads;
    std::vector<std::string> methods = o.methods;
    if (methods.empty()) methods = {"naive", "hash", "hash_visibility", "openvdb"};
#ifndef TOMATO_HAVE_OPENVDB
    methods.erase(std::remove(methods.begin(), methods.end(), "openvdb"), methods.end());
#endif
    const int repeats = o.quick ? 1 : o.repeats;
    const std::vector<std::pair<std::string, Real>> voxels = {{"r/2", kRadius / 2},
                                                              {"r/4", kRadius / 4}};
    const int total = int(sizes.size() * voxels.size() * methods.size() * threads.size());
    nlohmann::json runs = nlohmann::json::array();
    const int saved_threads = omp_get_max_threads();
    for (int n : sizes) {
        const Vec3Array x = settledDamBreak(n);
        const Membrane membrane = membraneThrough(x);
        for (const auto& [label, voxel] : voxels)
            for (const std::string& m : methods)
                for (int t : threads) {
                    if (o.progress)
                        o.progress(
                            m + " " + countLabel(n) + " " + label + " " + std::to_string(t) + "t",
                            total);
                    omp_set_num_threads(t);
                    Result r;
#ifdef TOMATO_HAVE_OPENVDB
                    if (m == "openvdb")
                        r = runOpenVdb(x, voxel, t, repeats);
                    else
#endif
                        r = runOurs(x, voxel, m, membrane, repeats);
                    runs.push_back({{"particles", x.size()},
                                    {"voxel", voxel},
                                    {"voxel_label", label},
                                    {"method", m},
                                    {"threads", t},
                                    {"seconds", r.seconds},
                                    {"triangles", r.triangles},
                                    {"samples_evaluated", r.samples},
                                    {"peak_bytes", r.peak_bytes}});
                }
    }
    omp_set_num_threads(saved_threads);
#ifdef TOMATO_HAVE_OPENVDB
    const bool vdb = true;
#else
    const bool vdb = false;
#endif
    return {{"runs", runs}, {"openvdb", vdb}};
}

}  // namespace tomato::bench
