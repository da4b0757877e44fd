#include "frame_export.h"

#include <QDir>
#include <QMetaObject>
#include <algorithm>
#include <memory>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/frame_files.h"
#include "render/renderer.h"
#include "scene/world.h"

namespace tomato::studio {

FrameExport::FrameExport(QObject* parent) : QObject(parent) {}

FrameExport::~FrameExport() {
    cancel();
    if (thread_.joinable()) thread_.join();
}

bool FrameExport::start(const SceneDesc& scene, const QString& folder, int frames) {
    if (running_) return false;
    if (thread_.joinable()) thread_.join();  // the last one has ended: it said finished
    cancel_ = false;
    running_ = true;
    thread_ = std::thread([this, scene, folder, frames] { run(scene, folder, frames); });
    return true;
}

void FrameExport::cancel() { cancel_ = true; }

void FrameExport::run(SceneDesc scene, QString folder, int frames) {
    const int total = std::max(0, std::min(frames, scene.frameCount()));
    int done = 0;
    QString error;
    try {
        if (!QDir().mkpath(folder))
            throw std::runtime_error("cannot make the folder " + folder.toStdString());
        const std::filesystem::path dir(folder.toStdString());
        World world(scene);
        // PNG frames as `tomato run --png` draws them: its renderer, its own context.
        std::unique_ptr<render::Renderer> renderer;
        if (scene.output.png) {
            renderer = std::make_unique<render::Renderer>();
            renderer->loadTextures(scene);
        }
        io::RibOutput rib;
        rib.on = scene.output.rib;
        for (int f = 1; f <= total && !cancel_; ++f) {
            world.advanceFrame();
            io::writeFrame(world, dir, f, rib);
            if (renderer) {
                render::RenderSettings rs;
                rs.width = scene.output.png_width;
                rs.height = scene.output.png_height;
                rs.cloth_color = scene.output.cloth_color;
                rs.particle_color = scene.output.particle_color;
                const std::vector<std::uint8_t> png =
                    render::encodePng(renderer->render(world, rs));
                io::writeFileAtomically((dir / io::frameName("frame_", f, ".png")).string(),
                                        [&](std::ostream& out) {
                                            out.write(reinterpret_cast<const char*>(png.data()),
                                                      static_cast<std::streamsize>(png.size()));
                                        },
                                        true);
            }
            done = f;
            QMetaObject::invokeMethod(this, [this, f, total] { Q_EMIT progress(f, total); });
        }
    } catch (const InstabilityError& e) {
        error = QString("unstable: ") + e.what();
    } catch (const std::exception& e) {
        error = QString::fromStdString(e.what());
    }
    const bool cancelled = error.isEmpty() && done < total;
    const QString message =
        !error.isEmpty()
            ? QString("export stopped after %1 of %2 frames: %3").arg(done).arg(total).arg(error)
        : cancelled ? QString("export cancelled after %1 of %2 frames").arg(done).arg(total)
                    : QString("exported %1 frames to %2").arg(total).arg(folder);
    QMetaObject::invokeMethod(this, [this, error, cancelled, message] {
        running_ = false;
        Q_EMIT finished(error.isEmpty() && !cancelled, cancelled, message);
    });
}

}  // namespace tomato::studio
