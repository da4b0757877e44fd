#include "harness/bench_fold.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::bench {

namespace {

// The sheet of scenes/meshes/folded_sheet.obj at n x n vertices: a 0.5 m bottom layer,
// a half-circle fold of radius 3 cm, a 0.4 m top layer above it, as wide as it is long
// (square cells), written as an OBJ; vertex i + n j, i along the sheet. Returns the pins:
// both ends of the bottom layer, whole (a sheet a metre wide held at six points would sag
// and fall with the top layer instead of catching it).
std::vector<int> writeFoldedSheet(const std::string& path, int n) {
    const Real bottom = 0.5, radius = 0.03, top = 0.4, pi = std::acos(Real(-1));
    const Real length = bottom + pi * radius + top;
    std::ofstream f(path);
    int end_of_bottom = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Real s = length * i / (n - 1), z = length * (Real(j) / (n - 1) - 0.5);
            Real x, y;
            if (s <= bottom) {
                x = s - bottom / 2, y = 0, end_of_bottom = std::max(end_of_bottom, i);
            } else if (s <= bottom + pi * radius) {
                const Real a = (s - bottom) / radius;
                x = bottom / 2 + radius * std::sin(a), y = radius - radius * std::cos(a);
            } else {
                x = bottom / 2 - (s - bottom - pi * radius), y = 2 * radius;
            }
            f << "v " << x << " " << y << " " << z << "\n";
        }
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const int a = i + n * j + 1, b = a + 1, c = a + n, d = c + 1;  // OBJ: 1-based
            if ((i + j) % 2 == 0)
                f << "f " << a << " " << b << " " << d << "\nf " << a << " " << d << " " << c
                  << "\n";
            else
                f << "f " << a << " " << b << " " << c << "\nf " << b << " " << d << " " << c
                  << "\n";
        }
    std::vector<int> pins;
    for (int j = 0; j < n; ++j) pins.push_back(n * j), pins.push_back(end_of_bottom + n * j);
    return pins;
}

// scenes/folding_cloth.tomato with that sheet, at 100 frames per second, with the given
// dt. The thickness keeps the scene's ratio to the spacing (3 mm at 2 cm): a thickness
// of several spacings would pair every element with its neighbours in the sheet.
std::string foldText(const std::string& mesh, const std::vector<int>& pins, int n, Real dt) {
    const Real spacing = 1.094 / (n - 1);
    std::ostringstream o;
    o.precision(17);
    o << "scene \"fold_bench\" {\n  duration 10 fps 100 gravity 0 -9.81 0\n"
      << "  cloth \"sheet\" { mesh \"" << mesh
      << "\" translate 0 1 0 mass 0.2 stretch 2000 shear 200 bend 5 damping projected "
         "0.05 air_friction 0.002 friction 0.3 0.2 thickness "
      << 0.15 * spacing << " self_contact on pin";
    for (int p : pins) o << " " << p;
    o << " integrator symplectic_euler dt " << dt << " }\n}\n";
    return o.str();
}

}  // namespace

nlohmann::json benchFold(const BenchFoldOptions& options) {
    std::vector<int> sizes = options.sizes;
    if (sizes.empty()) sizes = options.quick ? std::vector<int>{16} : std::vector<int>{64, 128};
    const int frames = options.quick ? 2 : options.frames;
    nlohmann::json out = nlohmann::json::array();
    for (int n : sizes) {
        if (options.progress)
            options.progress("fold " + std::to_string(n) + "^2", int(sizes.size()));
        const std::string mesh =
            (std::filesystem::temp_directory_path() / ("tomato_fold_" + std::to_string(n) + ".obj"))
                .string();
        const std::vector<int> pins = writeFoldedSheet(mesh, n);
        // The stable dt of this sheet, from the cloth's own prediction.
        Real dt = 0;
        {
            World probe(parseSceneString(foldText(mesh, pins, n, 1e-4)));
            dt = 0.9 * probe.cloths()[0].cloth().predictedMaxDt();
        }
        World w(parseSceneString(foldText(mesh, pins, n, dt)));
        // Up to the first contact (at most 1 s: the layers meet after about 0.13 s).
        int warm = 0;
        while (warm < 100) {
            ++warm;
            if (w.advanceFrame().cloths[0].contacts.value_or(0) > 0) break;
        }
        const long long steps0 = w.selfContactStage()->steps();
        const long long contacts0 = w.selfContactStage()->contacts();
        const long long fail0 = w.selfContactStage()->failSafeSteps();
        std::map<std::string, double> before;
        for (const auto& e : w.stages().entries()) before[e.name] = e.seconds;
        long long intersections = 0;
        for (int k = 0; k < frames; ++k)
            intersections += w.advanceFrame().cloths[0].intersections.value_or(0);
        std::map<std::string, double> sec;
        for (const auto& e : w.stages().entries()) sec[e.name] = e.seconds - before[e.name];
        const SelfContactStage& st = *w.selfContactStage();
        const double steps = double(st.steps() - steps0);
        const double contacts = double(st.contacts() - contacts0);
        const double cloth_us = 1e6 * sec["cloth"] / steps;
        const double self_us = 1e6 * sec["self_contact"] / steps;
        std::filesystem::remove(mesh);
        out.push_back(
            {{"grid", n},
             {"vertices", w.cloths()[0].cloth().vertexCount()},
             {"dt", dt},
             {"steps", long(steps)},
             {"warmup_steps", long(steps0)},
             {"us_per_step", {{"cloth", cloth_us}, {"self_contact", self_us}}},
             {"contacts_per_step", contacts / steps},
             {"us_per_contact", contacts > 0 ? 1e6 * sec["self_contact"] / contacts : 0.0},
             {"fail_safe_share", double(st.failSafeSteps() - fail0) / steps},
             {"self_contact_over_cloth", cloth_us > 0 ? self_us / cloth_us : 0.0},
             {"intersections", intersections}});
    }
    return out;
}

}  // namespace tomato::bench
