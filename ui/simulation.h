#pragma once
// The live simulation behind the viewport: a World (scene/world.h) advanced one frame at
// a time in a worker thread, so the interface never waits for the core. The GUI thread
// asks (load, step, play, drag) and hears back through queued signals; it reads the
// World only through lockWorld(), which the worker holds while it builds or advances
// it. Instability (InstabilityError) and bad scenes (InputError) come back as messages;
// after an instability the World is not stepped again until a reset.
#include <QObject>
#include <QString>
#include <QThread>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "display_surface.h"
#include "scene/scene_desc.h"
#include "scene/world.h"

namespace tomato::studio {

// What the live plots show of one frame (the frame record of `tomato run`'s report).
struct FramePoint {
    int frame = 0;
    double time = 0;
    double kinetic = 0, potential = 0;  // J
    double error_estimate = 0;          // step doubling, max over cloths
    double density_error = 0;           // max over fluids of their max (rho - rho0) / rho0
    bool has_cloth = false, has_fluid = false;
    std::vector<std::pair<QString, double>> stage_ms;  // each stage's time in this frame
};

class Simulation : public QObject {
    Q_OBJECT
  public:
    explicit Simulation(QObject* parent = nullptr);
    ~Simulation() override;

    // Builds a new World from `scene` (frame 0); emits loaded or failed.
    void load(const SceneDesc& scene);
    void reset();  // the last loaded scene, from frame 0
    void step();   // one frame, unless one is under way
    void play();   // frames one after the other until pause, the end or a failure
    void pause();
    bool isPlaying() const { return playing_; }
    bool isBusy() const { return busy_; }
    bool hasWorld() const { return has_world_; }
    int frame() const { return frame_; }
    double time() const { return time_; }
    long long framesDone() const { return frames_done_; }  // since construction
    // The time each stage of the World took in the last frame ("cloth 12.1 ms ...").
    const QString& stageText() const { return stage_text_; }
    // The last frame's measures, for the plots (valid in a frameDone handler).
    const FramePoint& lastPoint() const { return last_point_; }

    // Whether the fluid surface is extracted after each frame for the viewport
    // (display_surface.h); turning it on extracts it for the frame shown now.
    void setSurfaceShown(bool on);

    // A spring pulling `vertex` of cloth `cloth` toward `target`, stiffness k (N/m), in
    // the steps of the next frames (cloth::DragForce): the vertex is pulled, never moved.
    void setDrag(int cloth, Index vertex, const Vec3& target, Real k);
    void clearDrag();

    // The World, locked against the worker; null inside when there is none. try: gives
    // up at once (for painting while a frame is under way).
    struct Access {
        std::unique_lock<std::mutex> lock;
        const World* world = nullptr;
        const surface::SurfaceMesh* surface = nullptr;  // when the surface is shown
        explicit operator bool() const { return lock.owns_lock() && world; }
    };
    Access lockWorld(bool try_only = false) const;

  Q_SIGNALS:
    void loaded();
    void frameDone(int frame, double time);
    void failed(const QString& message);
    void playingChanged(bool playing);
    void surfaceReady();  // the surface asked for by setSurfaceShown was extracted

  private:
    void requestFrame();
    void onFrameDone(int frame, double time, bool at_end, const QString& stages);
    void onFailed(const QString& message, bool world_lost);

    QThread thread_;
    QObject* context_ = nullptr;  // lives in thread_: the target of the queued calls
    mutable std::mutex mutex_;
    std::unique_ptr<World> world_;  // guarded by mutex_
    bool stopped_ = false;          // guarded by mutex_: unstable, not stepped again
    SceneDesc scene_;               // the last loaded (GUI thread)
    bool playing_ = false, busy_ = false, has_world_ = false;
    int frame_ = 0;
    double time_ = 0;
    long long frames_done_ = 0;
    int generation_ = 0;  // load count: results of an older World are ignored
    QString stage_text_;
    FramePoint last_point_;
    bool surface_shown_ = false;         // guarded by mutex_
    DisplaySurface display_surface_;     // guarded by mutex_
    std::vector<double> stage_seconds_;  // worker thread: the stages' totals so far
};

}  // namespace tomato::studio
