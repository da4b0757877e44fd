// `tomato bench sph` in quick mode, and the fluid PLY writer (src/io, reached through
// the app library).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "harness/bench_sph.h"
#include "io/ply_writer.h"

using namespace tomato;

TEST(BenchSph, QuickRunReportsEveryCase) {
    bench::BenchSphOptions o;
    o.quick = true;
    o.threads = {1};
    const nlohmann::json j = bench::benchSph(o);
    ASSERT_EQ(j["runs"].size(), 3u);
    for (const auto& r : j["runs"]) {
        EXPECT_GT(r["particles"].get<long>(), 1000);
        EXPECT_EQ(r["steps"].get<int>(), 2);
        EXPECT_GT(r["us_per_particle_step"].get<double>(), 0);
        EXPECT_GT(r["sim_seconds_per_wall_second"].get<double>(), 0);
        EXPECT_LT(r["max_density_error"].get<double>(), 0.5);
    }
    bench::BenchSphOptions bad;
    bad.quick = true, bad.solvers = {"nonsense"};
    EXPECT_THROW(bench::benchSph(bad), InputError);
}

// The matched ladder: per DFSPH tolerance a WCSPH run whose mean density error is
// within match_within of DFSPH's (the secant search converges on the quick case), the
// ratios being WCSPH / DFSPH seconds per simulated second.
TEST(BenchSph, MatchedLadderFindsWcsphAtDfsphsError) {
    bench::BenchSphOptions o;
    o.quick = true;
    o.match_tolerances = {0.001, 0.0002};
    o.match_cfls = {0.15, 0.2};
    o.match_within = 0.1, o.match_max_runs = 6;
    const nlohmann::json j = bench::benchSph(o);
    ASSERT_EQ(j["matched"].size(), 1u);
    const auto& levels = j["matched"][0]["levels"];
    ASSERT_EQ(levels.size(), 2u);
    for (const auto& l : levels) {
        const double d = l["dfsph_mean_density_error"].get<double>(),
                     w = l["sph_mean_density_error"].get<double>();
        EXPECT_TRUE(l["matched"].get<bool>());
        EXPECT_NEAR(w / d, 1, 0.1);
        EXPECT_NEAR(l["sph"]["sound_speed"].get<double>() / std::sqrt(4 * 9.81 * 0.25),
                    l["sound_speed_factor"].get<double>(), 1e-9);
        EXPECT_NEAR(l["wall_ratio"].get<double>(),
                    l["sph_wall_per_sim_second"].get<double>() /
                        l["dfsph_wall_per_sim_second"].get<double>(),
                    1e-12);
        EXPECT_EQ(l["dfsph"]["density_tolerance"].get<double>(),
                  l["density_tolerance"].get<double>());
    }
    // Each level's DFSPH ran at its own CFL factor: the quick case times a fixed step
    // cfl h / vmax, so the step is proportional to it.
    EXPECT_EQ(levels[0]["cfl"].get<double>(), 0.15);
    EXPECT_EQ(levels[1]["cfl"].get<double>(), 0.2);
    EXPECT_NEAR(levels[1]["dfsph"]["dt"].get<double>() / levels[0]["dfsph"]["dt"].get<double>(),
                0.2 / 0.15, 1e-9);
    bench::BenchSphOptions bad = o;
    bad.match_tolerances = {0};
    EXPECT_THROW(bench::benchSph(bad), InputError);
    bad = o;
    bad.match_cfls = {0.15};  // one CFL for two tolerances
    EXPECT_THROW(bench::benchSph(bad), InputError);
    bad.match_cfls = {0.15, -0.2};
    EXPECT_THROW(bench::benchSph(bad), InputError);
}

// --pair-loops: the runs name the loops they used; portable and the default (fastest)
// give the same motion up to the order of the sums; an unknown name is bad input.
TEST(BenchSph, PairLoopsAreNamedAndChosen) {
    bench::BenchSphOptions o;
    o.quick = true;
    o.threads = {1};
    o.solvers = {"sph", "dfsph", "clavet"};
    const nlohmann::json best = bench::benchSph(o);
    o.pair_loops = "portable";
    o.solvers = {"sph", "dfsph"};
    const nlohmann::json portable = bench::benchSph(o);
    const std::vector<std::string> names = {best["runs"][0]["pair_loops"],
                                            best["runs"][1]["pair_loops"]};
    EXPECT_EQ(names[0], names[1]);
    EXPECT_TRUE(names[0] == "portable" || names[0] == "avx512") << names[0];
    EXPECT_EQ(best["runs"][2]["pair_loops"], "none");  // clavet has none
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(portable["runs"][k]["pair_loops"], "portable");
        const double e0 = portable["runs"][k]["mean_density_error"],
                     e1 = best["runs"][k]["mean_density_error"];
        EXPECT_NEAR(e1, e0, 1e-9 + 1e-6 * e0);
    }
    bench::BenchSphOptions bad = o;
    bad.pair_loops = "sse9";
    EXPECT_THROW(bench::benchSph(bad), InputError);
}

// --sph-cfl: WCSPH's fixed step is sph_cfl h / (c + vmax), reported as "sph_cfl".
TEST(BenchSph, SphCflSetsWcsphsStep) {
    bench::BenchSphOptions o;
    o.quick = true;
    o.threads = {1};
    o.solvers = {"sph"};
    EXPECT_EQ(o.sph_cfl, 0.8);  // the default: WCSPH's error does not depend on it up to ~1
    o.sph_cfl = 0.4;
    const nlohmann::json a = bench::benchSph(o);
    o.sph_cfl = 0.8;
    const nlohmann::json b = bench::benchSph(o);
    EXPECT_EQ(a["runs"][0]["sph_cfl"].get<double>(), 0.4);
    EXPECT_EQ(b["runs"][0]["sph_cfl"].get<double>(), 0.8);
    EXPECT_NEAR(b["runs"][0]["dt"].get<double>() / a["runs"][0]["dt"].get<double>(), 2, 1e-9);
    o.sph_cfl = 0;
    EXPECT_THROW(bench::benchSph(o), InputError);
}

TEST(FluidPly, WritesBinaryLittleEndianWithTheDocumentedHeader) {
    const std::string path =
        (std::filesystem::temp_directory_path() / "tomato_test_fluid.ply").string();
    Vec3Array x = {Vec3(1, 2, 3), Vec3(-1, 0.5, 0)}, v = {Vec3(0.1, 0.2, 0.3), Vec3(0, 0, -1)};
    std::vector<Real> rho = {1000, 998.5}, p = {12.5, 0};
    io::writeFluidPly(path, x, v, rho, p);
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string all = ss.str();
    const std::string end = "end_header\n";
    const auto at = all.find(end);
    ASSERT_NE(at, std::string::npos);
    const std::string header = all.substr(0, at + end.size());
    EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    EXPECT_NE(header.find("element vertex 2\n"), std::string::npos);
    EXPECT_NE(
        header.find("property float x\nproperty float y\nproperty float z\nproperty float vx\n"
                    "property float vy\nproperty float vz\nproperty float density\nproperty float "
                    "pressure\n"),
        std::string::npos);
    ASSERT_EQ(all.size() - header.size(), 2u * 8u * 4u);
    auto f = [&](int k) {
        const unsigned char* b =
            reinterpret_cast<const unsigned char*>(all.data() + header.size() + 4 * k);
        const std::uint32_t u = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                                std::uint32_t(b[2]) << 16 |
                                std::uint32_t(b[3]) << 24;  // little endian by construction
        float r;
        std::memcpy(&r, &u, 4);
        return r;
    };
    EXPECT_EQ(f(0), 1.0f);
    EXPECT_EQ(f(2), 3.0f);
    EXPECT_EQ(f(6), 1000.0f);
    EXPECT_EQ(f(7), 12.5f);
    EXPECT_EQ(f(8), -1.0f);
    EXPECT_EQ(f(14), 998.5f);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

    // Non-finite values: an error, and the previous file is untouched.
    rho[1] = std::numeric_limits<Real>::quiet_NaN();
    EXPECT_THROW(io::writeFluidPly(path, x, v, rho, p), InputError);
    EXPECT_EQ(std::filesystem::file_size(path), all.size());
    rho.pop_back();
    EXPECT_THROW(io::writeFluidPly(path, x, v, rho, p), InputError);
    std::filesystem::remove(path);
}
