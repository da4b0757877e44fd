// SPH dam-break benchmark (thesis 9.1), the program behind docs/benchmarks.md "## SPH"
// until `tomato bench sph` is wired in the CLI: it runs app::benchSph() (compiled in
// from src/app/bench_sph.cpp, since bench programs link only their module's library)
// and prints its JSON.
//   bench_fluid [--sizes 10000,100000] [--solvers sph,dfsph,clavet] [--threads 1,2]
//               [--duration 0.5] [--large-duration 0.1] [--start 0] [--steps N] [--sound-speed 10]
//               [--cfl 0.15] [--tolerance 0.0005] [--fixed-dt 0]
//               [--max-tolerance 0] [--divergence-tolerance 0.001] [--match 0.001,0.0005,0.0002,0.0001]
//               [--match-cfl 0.15,0.2] [--match-within 0.1] [--match-runs 5]
//               [--pair-loops portable|avx512] [--sph-cfl 0.8] [--quick]
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "../src/app/bench_sph.cpp"

namespace {

template <class T>
std::vector<T> listOf(const std::string& s) {
    std::vector<T> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');) {
        if (item.empty()) continue;
        if constexpr (std::is_same_v<T, std::string>) out.push_back(item);
        else out.push_back(T(std::stod(item)));
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    tomato::app::BenchSphOptions o;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        auto next = [&]() -> std::string {
            if (k + 1 >= argc) {
                std::cerr << a << " needs a value\n";
                std::exit(2);
            }
            return argv[++k];
        };
        if (a == "--sizes") o.sizes = listOf<long>(next());
        else if (a == "--solvers") o.solvers = listOf<std::string>(next());
        else if (a == "--threads") o.threads = listOf<int>(next());
        else if (a == "--duration") o.duration = std::stod(next());
        else if (a == "--large-duration") o.large_duration = std::stod(next());
        else if (a == "--tolerance") o.density_tolerance = std::stod(next());
        else if (a == "--start") o.start = std::stod(next());
        else if (a == "--steps") o.steps = std::stoi(next());
        else if (a == "--sound-speed") o.sound_speed_factor = std::stod(next());
        else if (a == "--cfl") o.cfl = std::stod(next());
        else if (a == "--sph-cfl") o.sph_cfl = std::stod(next());
        else if (a == "--fixed-dt") o.fixed_dt = std::stod(next());
        else if (a == "--max-tolerance") o.max_density_tolerance = std::stod(next());
        else if (a == "--divergence-tolerance") o.divergence_tolerance = std::stod(next());
        else if (a == "--match") o.match_tolerances = listOf<double>(next());
        else if (a == "--match-cfl") o.match_cfls = listOf<double>(next());
        else if (a == "--match-within") o.match_within = std::stod(next());
        else if (a == "--match-runs") o.match_max_runs = std::stoi(next());
        else if (a == "--pair-loops") o.pair_loops = next();
        else if (a == "--quick") o.quick = true;
        else if (a == "--json") continue;
        else {
            std::cerr << "unknown option " << a << '\n';
            return 2;
        }
    }
    try {
        std::cout << tomato::app::benchSph(o).dump(2) << '\n';
    } catch (const std::exception& e) {
        std::cerr << e.what() << '\n';
        return 1;
    }
    return 0;
}
