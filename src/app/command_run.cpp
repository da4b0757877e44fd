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
#include "io/obj_writer.h"
#include "io/ply_writer.h"
#include "io/report_writer.h"
#include "io/rib_writer.h"
#include "render/renderer.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::app {

namespace {

std::string frameName(const std::string& prefix, int frame, const std::string& ext) {
    std::ostringstream s;
    s << prefix << std::setw(4) << std::setfill('0') << frame << ext;
    return s.str();
}

// What the RIB files of a run share: their view is fixed at the first frame written
// (the scene's camera, or one that frames the scene's bounds then), so that a scene
// without a camera block does not get a camera that follows it around.
struct RibOutput {
    bool on = false;
    bool caustics = false;
    std::optional<CameraDesc> camera;
};

void writeFrame(const World& world, const std::filesystem::path& dir, int frame, RibOutput& rib) {
    const SceneDesc& scene = world.scene();
    if (rib.on) {
        io::RibSettings s;
        s.width = scene.output.png_width;
        s.height = scene.output.png_height;
        if (!rib.camera)
            rib.camera = io::ribCamera(scene, io::sceneBounds(world), s.width, s.height);
        s.camera = *rib.camera;
        // The renderer's image is named after its RIB file, apart from OpenGL's frame_<frame>.png.
        s.image = frameName("frame_", frame, "_rib.png");
        std::ostringstream title;
        title << "Tomato scene \"" << scene.name << "\", frame " << frame
              << ", t = " << world.time() << " s";
        s.title = title.str();
        if (rib.caustics) {
            s.caustics = true;
            s.caustic_map = frameName("frame_", frame, ".cpm");
            // The light shader the beauty pass names, next to the files that use it.
            if (frame == 1)
                io::writeFileAtomically((dir / "causticlight.sl").string(),
                                        [](std::ostream& out) { out << io::causticlightShader(); });
        }
        io::writeRibFile((dir / frameName("frame_", frame, ".rib")).string(), world, frame, s);
    }
    if (scene.output.obj)
        for (const auto& c : world.cloths())
            io::writeObj((dir / frameName("cloth_" + c.name() + "_", frame, ".obj")).string(),
                         c.cloth().positions(), c.cloth().triangles(), true, c.name());
    if (const surface::SurfaceMesh* m = world.surfaceMesh()) {
        io::writeObj((dir / frameName("surface_", frame, ".obj")).string(), m->positions,
                     m->normals, m->triangles, "surface");
        if (scene.output.ply)
            io::writeMeshPly((dir / frameName("surface_", frame, ".ply")).string(), m->positions,
                             m->normals, m->triangles);
    }
    if (scene.output.ply)
        for (const auto& f : world.fluids())
            io::writeFluidPly((dir / frameName("fluid_" + f.name + "_", frame, ".ply")).string(),
                              f.fluid->positions(), f.fluid->velocities(), f.fluid->densities(),
                              f.fluid->pressures());
}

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

    // Everything that can reject the input happens before the output folder is touched.
    std::optional<World> world;
    try {
        world.emplace(parseSceneFile(opt.scene));
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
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

    const fs::path dir(opt.out_dir);
    if (!prepareOutputFolder(dir, err)) return kBadInput;

    RunReport report;
    report.scene = scene.name;
    report.threads = omp_get_max_threads();
    Stopwatch wall;
    const std::size_t output_stage = world->stages().slot("output");
    RibOutput rib;
    rib.on = opt.rib || opt.rib_caustics || scene.output.rib;
    rib.caustics = opt.rib_caustics;
    // The render stage exists only when frames are drawn, so report.json lists it only then.
    const std::size_t render_stage = renderer ? world->stages().slot("render") : 0;
    int status = kOk;
    try {
        for (int f = 1; f <= frames; ++f) {
            report.frames.push_back(world->advanceFrame());
            {
                ScopedStage stage(world->stages(), output_stage);
                writeFrame(*world, dir, f, rib);
            }
            if (renderer) {
                ScopedStage stage(world->stages(), render_stage);
                report.frames.back().render_seconds = renderFrame(*renderer, *world, dir, f);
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
