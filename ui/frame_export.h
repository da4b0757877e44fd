#pragma once
// Export from the studio (File > Export frames): the frames of the edited scene written
// into a folder in the background, with the files `tomato run` writes for its output
// block (io/frame_files.h: OBJ, PLY, surface, RIB; PNG through the same renderer and
// PNG encoder), from a World of its own in a thread of its own, so the window and its
// live simulation go on. Every file is written atomically (io/atomic_file.h) and a
// cancel is taken between frames, so a cancelled export leaves whole frames and no
// half-written file.
#include <QObject>
#include <QString>
#include <atomic>
#include <thread>

#include "scene/scene_desc.h"

namespace tomato::studio {

class FrameExport : public QObject {
    Q_OBJECT
  public:
    explicit FrameExport(QObject* parent = nullptr);
    ~FrameExport() override;  // cancels the export under way and waits for it

    // Writes frames 1..`frames` (at most the scene's) of `scene` into `folder`, made
    // if needed; false when an export is under way.
    bool start(const SceneDesc& scene, const QString& folder, int frames);
    void cancel();
    bool isRunning() const { return running_; }

  Q_SIGNALS:
    void progress(int done, int total);
    // ok: every frame written; cancelled: stopped by cancel() after `done` frames;
    // otherwise `message` says what went wrong (an instability, a file not written).
    void finished(bool ok, bool cancelled, const QString& message);

  private:
    void run(SceneDesc scene, QString folder, int frames);

    std::thread thread_;
    std::atomic<bool> cancel_{false};
    bool running_ = false;  // GUI thread
};

}  // namespace tomato::studio
