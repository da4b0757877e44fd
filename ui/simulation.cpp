#include "simulation.h"

#include <QMetaObject>
#include <QStringList>
#include <algorithm>

#include "core/error.h"

namespace tomato::studio {

Simulation::Simulation(QObject* parent) : QObject(parent) {
    context_ = new QObject;
    context_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, context_, &QObject::deleteLater);
    thread_.setObjectName("tomato-simulation");
    thread_.start();
}

Simulation::~Simulation() {
    thread_.quit();
    thread_.wait();
}

Simulation::Access Simulation::lockWorld(bool try_only) const {
    Access a;
    a.lock = try_only ? std::unique_lock<std::mutex>(mutex_, std::try_to_lock)
                      : std::unique_lock<std::mutex>(mutex_);
    if (a.lock.owns_lock()) {
        a.world = world_.get();
        if (surface_shown_) a.surface = display_surface_.mesh();
    }
    return a;
}

void Simulation::setSurfaceShown(bool on) {
    QMetaObject::invokeMethod(context_, [this, on] {
        std::lock_guard lock(mutex_);
        surface_shown_ = on;
        if (!on) {
            display_surface_.clear();
            return;
        }
        try {
            if (world_) display_surface_.update(*world_);
        } catch (const std::exception&) {
            display_surface_.clear();  // nothing to show; the simulation goes on
        }
        QMetaObject::invokeMethod(this, [this] { Q_EMIT surfaceReady(); });
    });
}

void Simulation::load(const SceneDesc& scene) {
    scene_ = scene;
    pause();
    const int gen = ++generation_;
    busy_ = true;
    has_world_ = false;
    QMetaObject::invokeMethod(context_, [this, scene, gen] {
        QString error;
        try {
            auto w = std::make_unique<World>(scene);
            std::lock_guard lock(mutex_);
            world_ = std::move(w);
            stopped_ = false;
            stage_seconds_.clear();
            display_surface_.clear();
            if (surface_shown_) display_surface_.update(*world_);
        } catch (const std::exception& e) {
            std::lock_guard lock(mutex_);
            world_.reset();
            error = QString::fromStdString(e.what());
        }
        QMetaObject::invokeMethod(this, [this, gen, error] {
            if (gen != generation_) return;
            busy_ = false;
            frame_ = 0;
            time_ = 0;
            stage_text_.clear();
            last_point_ = FramePoint{};
            if (!error.isEmpty()) {
                onFailed(error, true);
                return;
            }
            has_world_ = true;
            Q_EMIT loaded();
            Q_EMIT frameDone(0, 0.0);
        });
    });
}

void Simulation::reset() { load(scene_); }

void Simulation::step() {
    if (busy_ || !has_world_) return;
    requestFrame();
}

void Simulation::play() {
    if (playing_ || !has_world_) return;
    playing_ = true;
    Q_EMIT playingChanged(true);
    if (!busy_) requestFrame();
}

void Simulation::pause() {
    if (!playing_) return;
    playing_ = false;
    Q_EMIT playingChanged(false);
}

void Simulation::requestFrame() {
    busy_ = true;
    const int gen = generation_;
    QMetaObject::invokeMethod(context_, [this, gen] {
        QString error;
        bool lost = false;
        int frame = 0;
        double time = 0;
        bool at_end = false;
        QStringList stages;
        FramePoint point;
        {
            std::lock_guard lock(mutex_);
            if (!world_ || stopped_) {
                error = "the simulation stopped: reset to run it again";
            } else {
                try {
                    const FrameRecord r = world_->advanceFrame();
                    point.kinetic = r.kinetic_energy;
                    point.potential = r.potential_energy;
                    point.error_estimate = r.error_estimate;
                    for (const auto& f : r.fluids)
                        point.density_error =
                            std::max<double>(point.density_error, f.max_density_error);
                    point.has_cloth = !r.cloths.empty();
                    point.has_fluid = !r.fluids.empty();
                    if (surface_shown_) display_surface_.update(*world_);
                } catch (const InstabilityError& e) {
                    stopped_ = true;
                    error = QString("unstable: ") + e.what();
                } catch (const std::exception& e) {
                    stopped_ = true;
                    lost = true;
                    error = QString::fromStdString(e.what());
                }
                frame = world_->frame();
                time = world_->time();
                const auto& entries = world_->stages().entries();
                stage_seconds_.resize(entries.size(), 0.0);
                for (std::size_t i = 0; i < entries.size(); ++i) {
                    const double d = entries[i].seconds - stage_seconds_[i];
                    stage_seconds_[i] = entries[i].seconds;
                    stages << QString("%1 %2 ms")
                                  .arg(QString::fromStdString(entries[i].name))
                                  .arg(1e3 * d, 0, 'f', 1);
                    point.stage_ms.emplace_back(QString::fromStdString(entries[i].name), 1e3 * d);
                }
                point.frame = frame;
                point.time = time;
                at_end = frame >= world_->scene().frameCount();
            }
        }
        const QString stage_text = stages.join("   ");
        QMetaObject::invokeMethod(this,
                                  [this, gen, error, lost, frame, time, at_end, stage_text, point] {
                                      if (gen != generation_) return;
                                      busy_ = false;
                                      if (!error.isEmpty()) {
                                          onFailed(error, lost);
                                      } else {
                                          last_point_ = point;
                                          onFrameDone(frame, time, at_end, stage_text);
                                      }
                                  });
    });
}

void Simulation::onFrameDone(int frame, double time, bool at_end, const QString& stages) {
    stage_text_ = stages;
    frame_ = frame;
    time_ = time;
    ++frames_done_;
    Q_EMIT frameDone(frame, time);  // the viewport draws it before the next is asked for
    if (at_end) pause();
    if (playing_) requestFrame();
}

void Simulation::onFailed(const QString& message, bool world_lost) {
    pause();
    if (world_lost) has_world_ = false;
    Q_EMIT failed(message);
}

void Simulation::setDrag(int cloth, Index vertex, const Vec3& target, Real k) {
    QMetaObject::invokeMethod(context_, [this, cloth, vertex, target, k] {
        std::lock_guard lock(mutex_);
        if (!world_ || cloth < 0 || cloth >= int(world_->cloths().size())) return;
        auto& c = world_->cloths()[cloth].cloth();
        if (vertex < 0 || vertex >= c.vertexCount()) return;
        c.clearDrag();
        c.setDragForce(vertex, target, k);
    });
}

void Simulation::clearDrag() {
    QMetaObject::invokeMethod(context_, [this] {
        std::lock_guard lock(mutex_);
        if (!world_) return;
        for (auto& c : world_->cloths()) c.cloth().clearDrag();
    });
}

}  // namespace tomato::studio
