#include <omp.h>
#include <unistd.h>

#include <filesystem>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "app/commands.h"
#include "core/error.h"
#include "core/timer.h"
#include "io/atomic_file.h"
#include "io/frame_files.h"
#include "io/obj_writer.h"
#include "io/ply_writer.h"
#include "io/report_writer.h"
#include "io/rib_writer.h"
#include "render/renderer.h"
#include "scene/checkpoint.h"
#include "scene/scene_confinement.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::app {

namespace {

using io::frameName;
using io::RibOutput;
using io::writeFrame;

// Draws the frame and writes frame_<frame>.png; returns the seconds it took.
double renderFrame(render::Renderer& renderer, const World& world, const std::filesystem::path& dir,
                   int frame) {
    Stopwatch watch;
    const OutputDesc& o = world.scene().output;
    render::RenderSettings rs;
    rs.width = o.png_width;
    rs.height = o.png_height;
    rs.cloth_color = o.cloth_color;
    rs.particle_color = o.particle_color;
    const std::vector<std::uint8_t> png = render::encodePng(renderer.render(world, rs));
    io::writeFileAtomically((dir / frameName("frame_", frame, ".png")).string(),
                            [&](std::ostream& out) {
                                out.write(reinterpret_cast<const char*>(png.data()),
                                          static_cast<std::streamsize>(png.size()));
                            },
                            true);
    return watch.seconds();
}

void fillReport(RunReport& report, const World& world, double wall) {
    report.steps = world.steps();
    report.coupling_steps = world.couplingSteps();
    report.simulated_seconds = world.time();
    report.wall_seconds = wall;
    report.stages.clear();
    for (const auto& s : world.stages().entries()) report.stages.push_back({s.name, s.seconds});
    report.events = world.events();
}

// The output folder is input too: a path that cannot be a writable folder is refused
// (exit 2) before anything is simulated or written.
bool prepareOutputFolder(const std::filesystem::path& dir, std::ostream& err) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string path = dir.string();
    const auto quoted = std::quoted(path);  // refers to `path`, which must outlive it
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
        err << "error: --out " << quoted
            << " exists and is not a folder; give a folder path (created if missing), or move the "
               "file away\n";
        return false;
    }
    fs::create_directories(dir, ec);
    if (ec) {
        err << "error: --out " << quoted << ": cannot create the output folder (" << ec.message()
            << "); give a folder path you can write to\n";
        return false;
    }
    if (access(dir.c_str(), W_OK | X_OK) != 0) {
        err << "error: --out " << quoted
            << ": the output folder is not writable; give a folder you can write to\n";
        return false;
    }
    return true;
}

}  // namespace

int runScene(const RunOptions& opt, std::ostream& out, std::ostream& err) {
    namespace fs = std::filesystem;
    if (opt.threads) {
        if (*opt.threads < 1) {
            err << "error: --threads must be >= 1 (the number of OpenMP threads), got "
                << *opt.threads << '\n';
            return kBadInput;
        }
        omp_set_num_threads(*opt.threads);
    }
    if (opt.frames && *opt.frames < 1) {
        err << "error: --frames must be >= 1 (the number of frames to simulate), got "
            << *opt.frames << '\n';
        return kBadInput;
    }
    if (opt.checkpoint_every < 0) {
        err << "error: --checkpoint-every must be >= 1 (frames between checkpoints), got "
            << opt.checkpoint_every << '\n';
        return kBadInput;
    }

    // --resume DIR: the output folder is DIR, and the scene, unless given, the one the
    // checkpoint names.
    std::string out_dir = opt.out_dir, scene_file = opt.scene;
    std::string checkpoint_bytes;
    if (!opt.resume.empty()) {
        std::error_code ec1, ec2;
        if (!out_dir.empty() && fs::weakly_canonical(fs::absolute(out_dir), ec1) !=
                                    fs::weakly_canonical(fs::absolute(opt.resume), ec2)) {
            err << "error: --resume " << std::quoted(opt.resume) << " and --out "
                << std::quoted(out_dir)
                << " differ; a resumed run writes into the folder it resumes (leave out --out)\n";
            return kBadInput;
        }
        out_dir = opt.resume;
        const fs::path ck = fs::path(opt.resume) / "checkpoint.bin";
        std::error_code ec;
        if (fs::exists(ck, ec)) {
            try {
                checkpoint_bytes = readCheckpointBytes(ck.string());
                if (scene_file.empty())
                    scene_file = checkpointSceneFile(checkpoint_bytes, ck.string());
            } catch (const CheckpointError& e) {
                err << "error: " << e.what() << '\n';
                return kBadInput;
            }
        } else if (scene_file.empty()) {
            err << "error: --resume " << std::quoted(opt.resume)
                << ": no checkpoint.bin there; give the SCENE too to start the run afresh\n";
            return kBadInput;
        } else if (!opt.quiet) {
            err << "note: no checkpoint in " << opt.resume << " yet; starting at frame 1\n";
        }
    }
    if (scene_file.empty() || out_dir.empty()) {
        err << "error: give SCENE and --out DIR (or --resume DIR)\n";
        return kBadInput;
    }
    if (!opt.confine.empty()) {
        std::error_code ec;
        if (!fs::is_directory(opt.confine, ec)) {
            err << "error: --confine " << std::quoted(opt.confine) << " is not a folder\n";
            return kBadInput;
        }
        for (const auto& [what, path] :
             {std::pair<const char*, std::string>{"the scene", scene_file}, {"--out", out_dir}})
            if (!insideFolder(path, opt.confine)) {
                err << "error: " << what << " " << std::quoted(path)
                    << " is outside the confinement folder " << opt.confine
                    << " (--confine; resolved to "
                    << fs::weakly_canonical(fs::absolute(path), ec).string() << ")\n";
                return kBadInput;
            }
    }

    // Everything that can reject the input happens before the output folder is touched.
    std::optional<World> world;
    try {
        SceneParseOptions parse_options;
        parse_options.confine = opt.confine;
        SceneDesc desc = parseSceneFile(scene_file, parse_options);
        if (!opt.confine.empty()) confineScene(desc, opt.confine);
        world.emplace(desc);
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
    RunProgress progress;
    progress.scene_file = scene_file;
    if (!checkpoint_bytes.empty()) {
        try {
            decodeCheckpoint(checkpoint_bytes, (fs::path(out_dir) / "checkpoint.bin").string(),
                             *world, progress);
        } catch (const CheckpointError& e) {
            err << "error: " << e.what() << '\n';
            return kBadInput;
        }
        progress.scene_file = scene_file;
        if (progress.threads != omp_get_max_threads() && !opt.quiet)
            err << "note: the checkpoint was written by a run with " << progress.threads
                << " thread(s), this one has " << omp_get_max_threads()
                << "; frames are byte-identical to an uninterrupted run only with the same "
                   "--threads\n";
    }
    progress.threads = omp_get_max_threads();
    const int checkpoint_every =
        opt.checkpoint_every > 0 ? opt.checkpoint_every : progress.checkpoint_every;
    progress.checkpoint_every = checkpoint_every;
    const SceneDesc& scene = world->scene();
    // The OpenGL context too is made before anything is written: without one, --png
    // cannot be honoured, which is an input error (exit 2) with nothing on disk.
    std::unique_ptr<render::Renderer> renderer;
    if (opt.png || scene.output.png) {
        render::GlBackend backend = render::GlBackend::Auto;
        if (!render::glBackendByName(opt.gl, backend)) {
            err << "error: --gl must be auto, egl or osmesa, got '" << opt.gl << "'\n";
            return kBadInput;
        }
        try {
            renderer = std::make_unique<render::Renderer>(backend);
            renderer->loadTextures(scene);
        } catch (const InputError& e) {
            err << e.what() << '\n';
            return kBadInput;
        }
    }
    const int frames = opt.frames ? std::min(*opt.frames, scene.frameCount()) : scene.frameCount();

    const fs::path dir(out_dir);
    if (!prepareOutputFolder(dir, err)) return kBadInput;

    // A killed run may have left the temporaries of atomic writes behind; its frames after
    // the checkpoint are written again.
    if (!opt.resume.empty()) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.is_regular_file(ec) && e.path().extension() == ".tmp") fs::remove(e.path(), ec);
    }
    RunReport& report = progress.report;
    report.scene = scene.name;
    report.threads = omp_get_max_threads();
    Stopwatch wall;
    const std::size_t output_stage = world->stages().slot("output");
    RibOutput rib;
    rib.on = opt.rib || opt.rib_caustics || scene.output.rib;
    rib.caustics = opt.rib_caustics;
    rib.camera = progress.rib_camera;
    const int first_frame = world->frame() + 1;
    // Writing checkpoints is a stage of its own, so report.json shows what they cost.
    const std::size_t checkpoint_stage =
        checkpoint_every > 0 ? world->stages().slot("checkpoint") : 0;
    // The render stage exists only when frames are drawn, so report.json lists it only then.
    const std::size_t render_stage = renderer ? world->stages().slot("render") : 0;
    int status = kOk;
    try {
        for (int f = first_frame; f <= frames; ++f) {
            report.frames.push_back(world->advanceFrame());
            {
                ScopedStage stage(world->stages(), output_stage);
                writeFrame(*world, dir, f, rib);
            }
            if (renderer) {
                ScopedStage stage(world->stages(), render_stage);
                report.frames.back().render_seconds = renderFrame(*renderer, *world, dir, f);
            }
            // After the frame's files: a run killed from here on resumes after frame f. The
            // last frame too, so that a later --resume with a larger --frames continues.
            if (checkpoint_every > 0 && (f % checkpoint_every == 0 || f == frames)) {
                ScopedStage stage(world->stages(), checkpoint_stage);
                progress.rib_camera = rib.camera;
                const std::string bytes = encodeCheckpoint(*world, progress);
                io::writeFileAtomically(
                    (dir / "checkpoint.bin").string(),
                    [&](std::ostream& o) { o.write(bytes.data(), std::streamsize(bytes.size())); },
                    true, true);
            }
            if (opt.progress && !opt.quiet) {
                err << "\r" << scene.name << ": frame " << f << "/" << frames
                    << "  t = " << std::fixed << std::setprecision(3) << world->time()
                    << " s  wall " << std::setprecision(1) << wall.seconds() << " s   "
                    << std::defaultfloat << std::flush;
            }
        }
        if (opt.progress && !opt.quiet) err << '\n';
        report.message = "simulated " + std::to_string(frames) + " frame(s)";
    } catch (const InstabilityError& e) {
        if (opt.progress && !opt.quiet) err << '\n';
        report.status = "unstable";
        report.message = e.what();
        err << "unstable: " << e.what() << '\n';
        status = kUnstable;
    } catch (const std::exception& e) {
        if (opt.progress && !opt.quiet) err << '\n';
        report.status = "error";
        report.message = e.what();
        err << "error: " << e.what() << '\n';
        status = kFailure;
    }
    fillReport(report, *world, wall.seconds());
    if (!opt.resume.empty() && !opt.quiet && first_frame > 1 && status == kOk)
        err << "resumed at frame " << first_frame << '\n';
    try {
        io::writeReport((dir / "report.json").string(), report);
    } catch (const std::exception& e) {
        err << "error: cannot write report.json: " << e.what() << '\n';
        return kFailure;
    }
    if (!opt.quiet && status == kOk)
        out << scene.name << ": " << frames << " frame(s), " << report.steps << " steps, "
            << std::setprecision(3) << report.wall_seconds << " s wall -> "
            << (dir / "report.json").string() << '\n';
    return status;
}

}  // namespace tomato::app
