#include "harness/bench_cloth_contact.h"

#include <map>
#include <sstream>

#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::bench {

namespace {

// The tablecloth scene's cloth and table at n x n vertices, starting on the table top (at
// its thickness above it), with no velocity filter (the consistent filter's analysis of a
// 128^2 cloth takes minutes), at dt.
std::string tableclothText(int n, Real dt) {
    std::ostringstream o;
    o.precision(17);
    o << "scene \"tablecloth_bench\" {\n  duration 10 fps " << 1 / dt << " gravity 0 -9.81 0\n"
      << "  cloth \"tablecloth\" { grid " << n << " " << n
      << " size 1.4 1.4 center 0 0.772 0 mass 0.5 stretch 3000 shear 60 bend 1 damping "
         "projected 0.05 air_friction 0.0005 thickness 0.012 integrator symplectic_euler dt "
      << dt << " }\n"
      << "  obstacle \"table\" { mesh \"" << TOMATO_SOURCE_DIR
      << "/scenes/meshes/table.obj\" friction 0.5 0.4 }\n}\n";
    return o.str();
}

}  // namespace

nlohmann::json benchClothContact(const BenchClothContactOptions& options) {
    std::vector<int> sizes = options.sizes;
    if (sizes.empty()) sizes = options.quick ? std::vector<int>{16} : std::vector<int>{64, 128};
    const int warmup = options.quick ? 4 : options.warmup;
    const int steps = options.quick ? 2 : options.steps;
    nlohmann::json out = nlohmann::json::array();
    for (int n : sizes) {
        if (options.progress)
            options.progress("tablecloth " + std::to_string(n) + "^2", int(sizes.size()));
        // 70 % of the cloth's predicted largest stable step.
        const Real dt =
            0.7 *
            World(parseSceneString(tableclothText(n, 1e-4))).cloths()[0].cloth().predictedMaxDt();
        World w(parseSceneString(tableclothText(n, dt)));
        for (int k = 0; k < warmup; ++k) w.advanceFrame();
        std::map<std::string, double> before;
        for (const auto& e : w.stages().entries()) before[e.name] = e.seconds;
        long long contacts = 0;
        for (int k = 0; k < steps; ++k) contacts += *w.advanceFrame().cloths[0].contacts;
        std::map<std::string, double> s;
        for (const auto& e : w.stages().entries()) s[e.name] = e.seconds - before[e.name];
        const double cloth = s["cloth"], contact = s["cloth_contact"];
        out.push_back({{"scene", "tablecloth_on_table"},
                       {"grid", n},
                       {"cloth_vertices", w.cloths()[0].cloth().vertexCount()},
                       {"dt", dt},
                       {"steps", steps},
                       {"us_per_step",
                        {{"cloth", 1e6 * cloth / steps}, {"cloth_contact", 1e6 * contact / steps}}},
                       {"contacts_per_step", double(contacts) / steps},
                       {"us_per_contact", contacts ? 1e6 * contact / double(contacts) : 0.0},
                       {"contact_over_cloth", cloth > 0 ? contact / cloth : 0.0}});
    }
    return out;
}

}  // namespace tomato::bench
