#include "harness/bench_hash.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <limits>
#include <memory>

#include "core/error.h"
#include "core/rng.h"
#include "core/timer.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/kd_tree_search.h"
#include "spatial/sorted_cell_list.h"
#include "spatial/uniform_hash.h"

namespace tomato::bench {

using namespace tomato::spatial;

namespace {

double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// A membrane: a grid of (n+1)^2 vertices, 2 n^2 triangles, side `size`, centred at c.
struct Mesh {
    Vec3Array x0, x1;
    std::vector<TriangleIndices> triangles;
};

void addGrid(Mesh& m, int n, Real size, const Vec3& centre) {
    const Index base = Index(m.x0.size());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.x0.push_back(centre +
                           Vec3((Real(i) / n - 0.5) * size, 0, (Real(j) / n - 0.5) * size));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = base + j * (n + 1) + i;
            m.triangles.push_back({a, a + 1, a + n + 1});
            m.triangles.push_back({a + 1, a + n + 2, a + n + 1});
        }
    m.x1 = m.x0;
}

// One thesis scene, simulated kinematically: the membranes wave (each step's vertex
// motion), the particles fall under gravity. What is timed is only the structures.
struct HashScene {
    std::string name;
    Mesh mesh;
    bool waving = false;
    // An unmoving mesh given to the structures as a static obstacle (addStaticTriangles:
    // both keep its cells between steps) rather than re-inserted every step.
    bool static_mesh = false;
    Vec3Array p0, p1, v;
    Real radius = 0.25, dt = 0.01;

    void reset(Rng& rng, const Vec3& block_min, Real spacing, int per_axis) {
        p0.clear();
        v.clear();
        for (int z = 0; z < per_axis; ++z)
            for (int y = 0; y < per_axis; ++y)
                for (int x = 0; x < per_axis; ++x) {
                    p0.push_back(block_min + spacing * Vec3(x, y, z) +
                                 rng.uniformVec(Vec3::Constant(-0.1 * spacing),
                                                Vec3::Constant(0.1 * spacing)));
                    v.push_back(Vec3(0, -3, 0));
                }
        p1 = p0;
    }
    void advance(int step) {
        mesh.x0 = mesh.x1;
        if (waving)
            for (Vec3& x : mesh.x1)
                x.y() = 0.3 * std::sin(0.7 * step + 0.5 * x.x()) * std::cos(0.4 * x.z());
        p0 = p1;
        for (std::size_t i = 0; i < p1.size(); ++i) {
            v[i].y() -= 9.81 * dt;
            p1[i] += dt * v[i];
        }
    }
};

HashScene makeClothScene(Rng& rng) {
    // Fig. 5.5: a cloth of ~1k triangles (size 2^-1, 99 % of the polygons in the
    // thesis) and ~1k particles falling on it.
    HashScene s;
    s.name = "cloth";
    s.waving = true;
    addGrid(s.mesh, 23, 11.5, Vec3(0, 0, 0));
    s.reset(rng, Vec3(-0.6, 1.0, -0.6), 0.125, 10);
    return s;
}

constexpr Real kSmallestPlate = 2.0;  // m

HashScene makePlatesScene(Rng& rng, Real smallest_plate) {
    // Fig. 5.1: plates of the same triangle count (512), each twice the size of the one
    // above, "so the triangles spread evenly over the classes"; ~2k triangles, ~1k
    // vertices. A plate of side L has triangles of box edge L/16 (+ 2 epsilon), i.e.
    // class dim = log2(L/16) + 1 (eq. 5.1). With the smallest plate of 2 m its triangles
    // (1/8 m) are in C^p = dim(r = 0.25) = 2^-2 and the others in 2^-1, 2^0, 2^1: one
    // plate per class (with plates of 1..8 m, C^p would hold the two smallest).
    HashScene s;
    s.name = "plates";
    for (int k = 0; k < 4; ++k)
        addGrid(s.mesh, 16, smallest_plate * std::ldexp(1.0, k), Vec3(0, 3.0 - k, 0));
    s.reset(rng, Vec3(-0.6, 3.5, -0.6), 0.125, 10);
    return s;
}

template <class Hash>
void timeScene(HashScene scene, Hash& hash, int steps, double& seconds, double& sph_seconds) {
    NeighbourLists lists;
    std::vector<CandidatePair> pairs;
    seconds = sph_seconds = 0;
    for (int k = 0; k < steps; ++k) {
        scene.advance(k);
        Stopwatch w;
        hash.beginStep();
        Index first = 0;
        if (!scene.static_mesh)
            first = hash.triangles().add(scene.mesh.x0, scene.mesh.x1, scene.mesh.triangles,
                                         hash.epsilon());
        else if (k == 0)
            first = hash.addStaticTriangles(scene.mesh.x1, scene.mesh.triangles);
        hash.insertTriangles();
        pairs.clear();
        hash.collectParticleCandidates(scene.p0, scene.p1, pairs);
        // Cloth vertices are checked (sec. 5.3.3.2, the thesis' vertex-triangle contacts);
        // the plates are static obstacles: an unmoving vertex of an unmoving mesh has no
        // contact to find, so no simulator would query it.
        if (scene.waving)
            hash.collectVertexCandidates(scene.mesh.x0, scene.mesh.x1, scene.mesh.triangles, first,
                                         pairs);
        seconds += w.seconds();
        Stopwatch ws;
        hash.build(scene.p1, scene.radius, lists);
        sph_seconds += ws.seconds();
    }
}

template <class MakeHash>
void bestOf(int repeats, const HashScene& scene, int steps, MakeHash make, double& seconds,
            double& sph) {
    seconds = sph = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r) {
        auto hash = make();
        double s = 0, p = 0;
        timeScene(scene, *hash, steps, s, p);
        seconds = std::min(seconds, s);
        sph = std::min(sph, p);
    }
}

// One case per structure (7 uniform cells, the hierarchical hash) of each scene.
constexpr int kCasesPerScene = 8;

nlohmann::json runScene(const HashScene& scene, int steps, int repeats,
                        const std::function<void(std::string)>& next) {
    nlohmann::json j;
    j["name"] = scene.name;
    j["triangles"] = scene.mesh.triangles.size();
    j["vertices"] = scene.mesh.x0.size();
    j["particles"] = scene.p0.size();
    j["steps"] = steps;
    j["static_mesh"] = scene.static_mesh;
    j["uniform"] = nlohmann::json::array();
    for (int e = -3; e <= 3; ++e) {
        const Real cell = std::ldexp(1.0, e);
        next(scene.name + " uniform 2^" + std::to_string(e));
        double s = 0, p = 0;
        bestOf(
            repeats, scene, steps, [&] { return std::make_unique<UniformHash>(cell); }, s, p);
        j["uniform"].push_back({{"cell", cell}, {"seconds", s}, {"sph_seconds", p}});
    }
    next(scene.name + " hierarchical");
    double s = 0, p = 0;
    const HierarchicalHash::Settings settings{.particle_radius = scene.radius};
    bestOf(
        repeats, scene, steps, [&] { return std::make_unique<HierarchicalHash>(settings); }, s, p);
    HierarchicalHash probe(settings);  // one step, to report the classes it chose
    double probe_seconds = 0, probe_sph = 0;
    timeScene(scene, probe, 1, probe_seconds, probe_sph);
    j["hierarchical"] = {{"seconds", s}, {"sph_seconds", p}, {"classes", probe.classExponents()}};
    return j;
}

// Jittered grid (spacing a, jitter +-0.25 a), shuffled; r = 2.2 a gives ~40 neighbours.
Vec3Array scalePoints(long n, Real& radius) {
    const int side = int(std::ceil(std::cbrt(double(n))));
    const Real a = 1.0 / side;
    radius = 2.2 * a;
    Rng rng(0x5ca1e);
    Vec3Array p;
    p.reserve(std::size_t(n));
    for (int z = 0; z < side && long(p.size()) < n; ++z)
        for (int y = 0; y < side && long(p.size()) < n; ++y)
            for (int x = 0; x < side && long(p.size()) < n; ++x)
                p.push_back(a * Vec3(x, y, z) +
                            rng.uniformVec(Vec3::Constant(-0.25 * a), Vec3::Constant(0.25 * a)));
    std::shuffle(p.begin(), p.end(), rng.engine());
    return p;
}

template <class Search>
nlohmann::json runScale(long n, const Vec3Array& points, Real radius) {
    Search search;
    NeighbourLists lists;
    Stopwatch first;
    search.build(points, radius, lists);
    const double first_seconds = first.seconds();
    Stopwatch again;
    const double cpu0 = threadCpuSeconds();
    search.build(points, radius, lists);
    const double cpu = threadCpuSeconds() - cpu0;
    const double seconds = again.seconds();
    const std::size_t bytes = search.memoryBytes() + lists.offsets.capacity() * sizeof(Index) +
                              lists.indices.capacity() * sizeof(Index);
    return {
        {"n", n},
        {"structure", search.name()},
        {"seconds", seconds},
        {"first_seconds", first_seconds},
        {"cpu_seconds", cpu},
        {"bytes", bytes},
        {"neighbours_per_particle", double(lists.indices.size()) / double(std::max<long>(n, 1))}};
}

bool wanted(const BenchHashOptions& o, const std::string& s) {
    return o.structures.empty() ||
           std::find(o.structures.begin(), o.structures.end(), s) != o.structures.end();
}

}  // namespace

nlohmann::json benchHash(const BenchHashOptions& options) {
    const int steps = options.quick ? 2 : 20;
    const int repeats = options.quick ? 1 : 3;
    std::vector<long> sizes = options.scale_sizes;
    if (sizes.empty())
        sizes = options.quick ? std::vector<long>{2000} : std::vector<long>{10000, 100000, 1000000};
    const std::vector<std::string> all = {"hierarchical", "uniform", "cell_list", "nanoflann"};
    for (const std::string& s : options.structures)
        if (std::find(all.begin(), all.end(), s) == all.end())
            throw InputError("bench hash: unknown structure '" + s +
                             "' (hierarchical, uniform, cell_list, nanoflann)");
    for (long n : sizes)
        if (n < 1) throw InputError("bench hash: sizes must be >= 1, got " + std::to_string(n));
    const int structures = int(std::count_if(
        all.begin(), all.end(), [&](const std::string& s) { return wanted(options, s); }));
    const int total = (options.scenes ? 2 * kCasesPerScene : 0) + int(sizes.size()) * structures;
    auto next = [&](const std::string& label) {
        if (options.progress) options.progress(label, total);
    };
    // Every structure of one run uses the same thread count; the caller's is restored.
    struct ThreadCount {
        int saved = omp_get_max_threads();
        ~ThreadCount() { omp_set_num_threads(saved); }
    } restore;
    omp_set_num_threads(std::max(options.threads, 1));
    nlohmann::json out;
    out["threads"] = std::max(options.threads, 1);
    out["scenes"] = nlohmann::json::array();
    if (options.scenes) {
        Rng rng(55);
        out["scenes"].push_back(runScene(makeClothScene(rng), steps, repeats, next));
        HashScene plates = makePlatesScene(rng, kSmallestPlate);
        // The plates do not move: a simulator gives them once as a static obstacle. The
        // thesis re-inserts them every step (reinsert_plates, for the comparison).
        plates.static_mesh = !options.reinsert_plates;
        out["scenes"].push_back(runScene(plates, steps, repeats, next));
    }
    out["scale"] = nlohmann::json::array();
    for (long n : sizes) {
        Real radius = 0;
        const Vec3Array points = scalePoints(n, radius);
        const std::string at = "scale " + countLabel(n) + " ";
        if (wanted(options, "hierarchical")) {
            next(at + "hierarchical");
            out["scale"].push_back(runScale<HierarchicalHash>(n, points, radius));
        }
        if (wanted(options, "uniform")) {
            next(at + "uniform");
            out["scale"].push_back(runScale<UniformHash>(n, points, radius));
        }
        if (wanted(options, "cell_list")) {
            next(at + "cell_list");
            out["scale"].push_back(runScale<SortedCellList>(n, points, radius));
        }
        if (wanted(options, "nanoflann")) {
            next(at + "nanoflann");
            out["scale"].push_back(runScale<KdTreeSearch>(n, points, radius));
        }
    }
    return out;
}

}  // namespace tomato::bench
