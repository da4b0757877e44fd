#include "harness/bench_render.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include "core/error.h"
#include "render/renderer.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::bench {

namespace {

double now() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// The handkerchief of scenes/handkerchief.tomato, written out here so the benchmark
// does not depend on where the sample scenes are installed.
const char* kHandkerchief =
    "scene \"handkerchief\" { duration 5.0 fps 30\n"
    "  cloth \"hanky\" { grid 32 32 size 0.6 0.6 center 0 1 0\n"
    "    mass 0.2 stretch 2000 shear 200 bend 20 damping projected 0.05 air_friction 0.002\n"
    "    pin 0 31 integrator symplectic_euler dt 0.00015 }\n}\n";

// A dam-break column of `spacing` (0.0108 m: 37 x 74 x 37 = 101,306 particles) in a
// tank, and a 128 x 128 cloth above the empty half of the tank.
std::string damScene(double spacing, int cloth_n) {
    return "scene \"dam_cloth\" { duration 1 fps 30\n"
           "  fluid \"water\" { block min 0.005 0.005 0.005 max 0.405 0.805 0.395 spacing " +
           std::to_string(spacing) + " radius " + std::to_string(2 * spacing) +
           " solver dfsph }\n"
           "  obstacle \"tank\" { box min 0 0 0 max 1.6 1.0 0.4 inside }\n"
           "  cloth \"sheet\" { grid " +
           std::to_string(cloth_n) + " " + std::to_string(cloth_n) +
           " size 0.8 0.4 center 1.1 1.2 0.2 pin corners integrator symplectic_euler dt 0.0002 "
           "}\n}\n";
}

}  // namespace

nlohmann::json benchRender(const BenchRenderOptions& o) {
    render::GlBackend backend;
    if (!render::glBackendByName(o.gl, backend))
        throw InputError("--gl must be auto, egl or osmesa, got '" + o.gl + "'");
    if (o.frames < 1) throw InputError("--frames must be >= 1, got " + std::to_string(o.frames));
    std::vector<int> threads = o.threads.empty() ? std::vector<int>{1, 2} : o.threads;
    if (o.quick && o.threads.empty()) threads = {1};
    std::vector<std::pair<int, int>> sizes = {{640, 480}, {1920, 1080}};
    if (o.quick) sizes = {{160, 120}};
    const int frames = o.quick ? std::min(o.frames, 2) : o.frames;

    struct Case {
        std::string name;
        std::unique_ptr<World> world;
    };
    std::vector<Case> cases;
    cases.push_back({"handkerchief", std::make_unique<World>(parseSceneString(kHandkerchief))});
    for (int f = 0; f < (o.quick ? 2 : 10); ++f) cases.back().world->advanceFrame();
    cases.push_back({o.quick ? "dam_cloth_quick" : "dam_cloth_1e5",
                     std::make_unique<World>(
                         parseSceneString(o.quick ? damScene(0.03, 16) : damScene(0.0108, 128)))});

    nlohmann::json report;
    report["runs"] = nlohmann::json::array();
    const int total = static_cast<int>(threads.size() * cases.size() * sizes.size());
    const char* old_env = std::getenv("LP_NUM_THREADS");
    const std::string saved = old_env ? old_env : "";
    double best_target = -1;
    for (int t : threads) {
        // llvmpipe reads its thread count when a context's screen is made.
        setenv("LP_NUM_THREADS", std::to_string(t).c_str(), 1);
        render::Renderer renderer(backend);
        if (!report.contains("renderer")) report["renderer"] = renderer.rendererName();
        for (const Case& c : cases)
            for (const auto& [w, h] : sizes) {
                if (o.progress)
                    o.progress(c.name + " " + std::to_string(w) + "x" + std::to_string(h) + ", " +
                                   std::to_string(t) + " thread" + (t == 1 ? "" : "s"),
                               total);
                render::RenderSettings rs;
                rs.width = w;
                rs.height = h;
                renderer.render(*c.world, rs);  // warm-up: buffers of this size
                double render_s = 0, png_s = 0, best = 1e300;
                std::size_t bytes = 0;
                for (int f = 0; f < frames; ++f) {
                    const double t0 = now();
                    const render::Image img = renderer.render(*c.world, rs);
                    const double t1 = now();
                    bytes = render::encodePng(img).size();
                    const double t2 = now();
                    render_s += t1 - t0;
                    png_s += t2 - t1;
                    best = std::min(best, t2 - t0);
                }
                std::size_t particles = 0, vertices = 0;
                for (const auto& fl : c.world->fluids()) particles += fl.fluid->particleCount();
                for (const auto& cl : c.world->cloths()) vertices += cl.cloth().positions().size();
                report["runs"].push_back({{"scene", c.name},
                                          {"width", w},
                                          {"height", h},
                                          {"llvmpipe_threads", t},
                                          {"backend", render::glBackendName(renderer.backend())},
                                          {"particles", particles},
                                          {"cloth_vertices", vertices},
                                          {"frames", frames},
                                          {"render_seconds", render_s / frames},
                                          {"png_seconds", png_s / frames},
                                          {"frame_seconds", (render_s + png_s) / frames},
                                          {"frame_seconds_min", best},
                                          {"png_bytes", bytes}});
                if (&c == &cases.back() && w == 1920 && (best_target < 0 || best < best_target))
                    best_target = best;
            }
    }
    if (old_env)
        setenv("LP_NUM_THREADS", saved.c_str(), 1);
    else
        unsetenv("LP_NUM_THREADS");
    if (!o.quick)
        report["target"] = {{"scene", cases.back().name},
                            {"width", 1920},
                            {"height", 1080},
                            {"seconds", 0.3},
                            {"best_frame_seconds", best_target},
                            {"met", best_target >= 0 && best_target < 0.3}};
    return report;
}

}  // namespace tomato::bench
