// Google Benchmark: full neighbour-list builds of the hierarchical hash and the
// references on shuffled jittered grids (~40 neighbours), and one broad-phase step.
// The thesis-table reproduction is `tomato bench hash --json` (bench/harness/bench_hash.cpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/kd_tree_search.h"
#include "spatial/sorted_cell_list.h"
#include "spatial/uniform_hash.h"

using namespace tomato;
using namespace tomato::spatial;

namespace {
Vec3Array jitteredShuffled(long n, Real& radius) {
    const int side = int(std::ceil(std::cbrt(double(n))));
    const Real a = 1.0 / side;
    radius = 2.2 * a;
    Rng rng(3);
    Vec3Array p;
    for (int z = 0; z < side && long(p.size()) < n; ++z)
        for (int y = 0; y < side && long(p.size()) < n; ++y)
            for (int x = 0; x < side && long(p.size()) < n; ++x)
                p.push_back(a * Vec3(x, y, z) +
                            rng.uniformVec(Vec3::Constant(-0.25 * a), Vec3::Constant(0.25 * a)));
    std::shuffle(p.begin(), p.end(), rng.engine());
    return p;
}

template <class Search>
void BM_NeighbourLists(benchmark::State& state) {
    Real radius = 0;
    const Vec3Array p = jitteredShuffled(state.range(0), radius);
    Search search;
    NeighbourLists lists;
    search.build(p, radius, lists);  // warm-up: the structure is reused as in a simulation
    for (auto _ : state) {
        search.build(p, radius, lists);
        benchmark::DoNotOptimize(lists.indices.data());
    }
    state.counters["neighbours"] = double(lists.indices.size()) / double(p.size());
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_HierarchicalBroadPhase(benchmark::State& state) {
    // A 64x64 cloth sheet and 4096 particles crossing it.
    const int n = 64;
    Vec3Array x0, x1, p0, p1;
    std::vector<TriangleIndices> tris;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) x0.push_back(Vec3(i * 0.05, 0, j * 0.05));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            tris.push_back({a, a + 1, a + n + 1});
            tris.push_back({a + 1, a + n + 2, a + n + 1});
        }
    x1 = x0;
    for (Vec3& v : x1) v.y() += 0.01;
    Rng rng(4);
    for (int k = 0; k < 4096; ++k) {
        p0.push_back(rng.uniformVec(Vec3(0, -0.05, 0), Vec3(3.2, 0.05, 3.2)));
        p1.push_back(p0.back() + Vec3(0, -0.03, 0));
    }
    HierarchicalHash h({.particle_radius = 0.025});
    std::vector<CandidatePair> pairs;
    for (auto _ : state) {
        h.beginStep();
        const Index first = h.triangles().add(x0, x1, tris, h.epsilon());
        h.insertTriangles();
        pairs.clear();
        h.collectParticleCandidates(p0, p1, pairs);
        h.collectVertexCandidates(x0, x1, tris, first, pairs);  // own triangles filtered
        benchmark::DoNotOptimize(pairs.data());
    }
}
}  // namespace

BENCHMARK(BM_NeighbourLists<HierarchicalHash>)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighbourLists<UniformHash>)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighbourLists<SortedCellList>)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighbourLists<KdTreeSearch>)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HierarchicalBroadPhase)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
