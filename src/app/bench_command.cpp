#include "app/bench_command.h"

#include <CLI/CLI.hpp>
#include <optional>
#include <ostream>

#include "app/commands.h"
#include "app/progress.h"
#include "core/error.h"

namespace tomato::app {

namespace {

void addCommonFlags(CLI::App* sub, bool& quick) {
    sub->add_flag("--json")->description(
        "print the JSON report (the only format; accepted for scripts)");
    sub->add_flag("--quick", quick, "tiny sizes and few steps: a smoke test of seconds");
}

}  // namespace

CLI::App* addBenchCommand(CLI::App& app, BenchCommand& c) {
    auto* bench =
        app.add_subcommand("bench", "Thesis reproductions and scale benchmarks (JSON on stdout)");
    bench->require_subcommand(1);

    auto* hash = bench->add_subcommand(
        "hash", "Fig. 5.6 (hierarchical against uniform hash) and neighbour-list scale");
    hash->callback([&c] { c.what = "hash"; });
    addCommonFlags(hash, c.hash.quick);
    hash->add_option("--sizes", c.hash.scale_sizes,
                     "scale table particle counts (default 10000 100000 1000000)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    hash->add_option("--threads", c.hash.threads, "OpenMP threads")
        ->capture_default_str()
        ->check(CLI::Range(1, 4096));
    hash->add_option(
            "--structures", c.hash.structures,
            "scale table structures: hierarchical uniform cell_list nanoflann (default all)")
        ->delimiter(',');
    hash->add_flag("!--no-scenes", c.hash.scenes, "only the scale table, not the fig. 5.6 scenes");
    hash->add_flag("--reinsert-plates", c.hash.reinsert_plates,
                   "re-insert the plates of fig. 5.1 every step, as the thesis does (default: a "
                   "static obstacle)");

    auto* sph = bench->add_subcommand(
        "sph", "SPH solvers on a dam break (thesis 9.1), or the matched DFSPH/WCSPH ladder");
    sph->callback([&c] { c.what = "sph"; });
    addCommonFlags(sph, c.sph.quick);
    sph->add_option("--sizes", c.sph.sizes, "particle counts (default 10000 100000)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    sph->add_option("--solvers", c.sph.solvers, "solvers: sph dfsph clavet (default all three)")
        ->delimiter(',');
    sph->add_option("--threads", c.sph.threads, "thread counts (default 1 2)")
        ->delimiter(',')
        ->check(CLI::Range(1, 4096));
    sph->add_option("--duration", c.sph.duration, "simulated seconds timed per run")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sph->add_option("--large-duration", c.sph.large_duration,
                    "the same for runs of more than 50,000 particles")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sph->add_option("--steps", c.sph.steps, "time this many steps instead of a duration (quick: 2)")
        ->check(CLI::PositiveNumber);
    sph->add_option("--sound-speed", c.sph.sound_speed_factor,
                    "sph, clavet: sound speed c = F x vmax")
        ->capture_default_str();
    sph->add_option("--sph-cfl", c.sph.sph_cfl,
                    "sph: WCSPH's step dt = F h / (c + vmax) (0.4: the classical one)")
        ->capture_default_str();
    sph->add_option("--cfl", c.sph.cfl,
                    "dfsph: CFL factor of its adaptive step (fraction of h at vmax)")
        ->capture_default_str();
    sph->add_option("--tolerance", c.sph.density_tolerance,
                    "dfsph: mean density error target (fraction of rho0)")
        ->capture_default_str();
    sph->add_option("--max-tolerance", c.sph.max_density_tolerance,
                    "dfsph: also bound the worst particle's compression (0: no bound)")
        ->capture_default_str();
    sph->add_option("--divergence-tolerance", c.sph.divergence_tolerance,
                    "dfsph: the divergence solve's per-step density change")
        ->capture_default_str();
    sph->add_option("--fixed-dt", c.sph.fixed_dt,
                    "every solver at this fixed step (0: each its own)")
        ->capture_default_str();
    sph->add_option(
           "--match", c.sph.match_tolerances,
           "the matched ladder at these DFSPH tolerances (WCSPH's sound speed searched to DFSPH's "
           "measured density error at each), e.g. 0.001 0.0002")
        ->delimiter(',');
    sph->add_option("--match-cfl", c.sph.match_cfls,
                    "ladder: DFSPH's CFL factor per --match tolerance (default --cfl)")
        ->delimiter(',');
    sph->add_option(
        "--pair-loops", c.sph.pair_loops,
        "sph, dfsph pair loops: portable or avx512 (default: the fastest this processor runs)");

    auto* cloth = bench->add_subcommand(
        "cloth", "Cloth figs. 4.9, 4.12, 4.13, the filter and the stiff sheet");
    cloth->callback([&c] { c.what = "cloth"; });
    addCommonFlags(cloth, c.cloth.quick);
    cloth
        ->add_option("--sizes", c.cloth.sizes,
                     "fig. 4.12 grid sizes N, N x N vertices (default 16 32 64 128 256)")
        ->delimiter(',')
        ->check(CLI::Range(2, 4096));
    cloth->add_option("--threads", c.cloth.threads, "OpenMP threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    cloth->add_flag("!--no-stiff", c.cloth.stiff, "leave out the stiff 128^2 backward-Euler rows");

    auto* contact = bench->add_subcommand(
        "contact",
        "Contact (thesis ch. 6): vertex-face CCD per query on random and near-contact sets");
    contact->callback([&c] { c.what = "contact"; });
    addCommonFlags(contact, c.contact.quick);
    contact->add_option("--queries", c.contact.queries, "CCD queries per set")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    auto* surface = bench->add_subcommand(
        "surface",
        "Fluid surface (ch. 7): naive, hash reuse, visibility, OpenVDB on a settled dam break");
    surface->callback([&c] { c.what = "surface"; });
    addCommonFlags(surface, c.surface.quick);
    surface->add_flag("--large", c.surface.large, "add the 1e6-particle runs (minutes)");
    surface->add_option("--sizes", c.surface.sizes, "particle counts (default 100000)")
        ->check(CLI::PositiveNumber);
    surface->add_option("--threads", c.surface.threads, "thread counts (default 1 2)")
        ->check(CLI::PositiveNumber);
    surface
        ->add_option("--methods", c.surface.methods,
                     "naive hash hash_visibility openvdb (default all)")
        ->check(CLI::IsMember({"naive", "hash", "hash_visibility", "openvdb"}));
    surface->add_option("--repeats", c.surface.repeats, "timed runs per case; the best is kept")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    contact
        ->add_option("--pour-sizes", c.pour.sizes,
                     "pour scene particle counts (default 10000 100000)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    contact->add_option("--pour-steps", c.pour.steps, "timed coupling steps per pour run")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    contact->add_flag("!--no-pour", c.pour_enabled, "only the CCD rows, not the pour scene");
    contact
        ->add_option("--fold-sizes", c.fold.sizes,
                     "folding cloth grid sides, N x N vertices (default 64 128)")
        ->delimiter(',')
        ->check(CLI::Range(4, 1024));
    contact->add_option("--fold-frames", c.fold.frames, "timed frames (0.01 s) per folding run")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    contact->add_flag("!--no-fold", c.fold_enabled, "leave out the folding cloth (self-contact)");
    contact
        ->add_option("--cloth-sizes", c.cloth_contact.sizes,
                     "tablecloth grid sizes N, N x N vertices (default 64 128)")
        ->delimiter(',')
        ->check(CLI::Range(2, 4096));
    contact->add_flag("!--no-cloth", c.cloth_contact_enabled,
                      "leave out the cloth-obstacle rows (the tablecloth scene)");

    auto* render = bench->add_subcommand(
        "render", "Off-screen frames: drawing and PNG encoding at 640x480 and 1920x1080");
    render->callback([&c] { c.what = "render"; });
    addCommonFlags(render, c.render.quick);
    render->add_option("--threads", c.render.threads, "llvmpipe threads (default 1 2)")
        ->delimiter(',')
        ->check(CLI::Range(1, 256));
    render->add_option("--frames", c.render.frames, "timed frames per run")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    render->add_option("--gl", c.render.gl, "auto, egl or osmesa")->capture_default_str();
    return bench;
}

int runBench(BenchCommand c, std::ostream& out, std::ostream& err, bool progress) {
    std::optional<Progress> line;
    auto hook = [&](const std::string& label, int total) {
        if (!line) line.emplace(err, progress, "bench " + c.what, total);
        line->advance(label);
    };
    try {
        nlohmann::json report;
        if (c.what == "hash") {
            c.hash.progress = hook;
            report = bench::benchHash(c.hash);
        } else if (c.what == "sph") {
            c.sph.progress = hook;
            report = bench::benchSph(c.sph);
        } else if (c.what == "cloth") {
            c.cloth.progress = hook;
            report = bench::benchCloth(c.cloth);
        } else if (c.what == "contact") {
            c.contact.progress = hook;
            report = bench::benchContact(c.contact);
            if (c.pour_enabled) {
                c.pour.progress = hook;
                c.pour.quick = c.contact.quick;
                report["pour"] = bench::benchPour(c.pour);
            }
            if (c.fold_enabled) {
                c.fold.progress = hook;
                c.fold.quick = c.contact.quick;
                report["fold"] = bench::benchFold(c.fold);
            }
            if (c.cloth_contact_enabled) {
                c.cloth_contact.progress = hook;
                c.cloth_contact.quick = c.contact.quick;
                report["cloth"] = bench::benchClothContact(c.cloth_contact);
            }
        } else if (c.what == "surface") {
            c.surface.progress = hook;
            report = bench::benchSurface(c.surface);
        } else if (c.what == "render") {
            c.render.progress = hook;
            report = bench::benchRender(c.render);
        } else {
            err << "error: bench: give hash, sph, cloth, contact, surface or render\n";
            return kBadInput;
        }
        if (line) line->finish();
        out << report.dump(2) << '\n';
        return kOk;
    } catch (const InputError& e) {
        line.reset();             // ends a drawn line before the message
        err << e.what() << '\n';  // what() starts with "error: "
        return kBadInput;
    }
}

}  // namespace tomato::app
