#pragma once
// The studio's window: the object tree and the property editor on the left, the
// viewport in the middle with a message bar above it, the live plots below it, and the
// simulation controls (play/pause, step, reset, the simulated time) and the object
// controls (add, remove) in the toolbar. Every change of the scene restarts the
// simulation from frame 0 with the edited scene. Errors (a scene that
// does not parse, an instability) are shown in the message bar, never as a crash and
// never by replacing the open scene.
#include <QLabel>
#include <QMainWindow>
#include <QToolBar>
#include <QTreeWidget>

#include "frame_export.h"
#include "property_editor.h"
#include "scene_document.h"
#include "simulation.h"
#include "viewport_widget.h"

class QAction;
class QMenu;
class QProgressDialog;

namespace tomato::studio {

class PlotPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(QWidget* parent = nullptr);

    // Opens a scene (asking first about unsaved changes); false, with the error in the
    // message bar, when it could not, and the open scene is kept.
    bool openFile(const QString& path);
    bool save();
    bool saveAs(const QString& path);

    SceneDocument* document() { return &document_; }
    Simulation* simulation() { return &simulation_; }
    ViewportWidget* viewport() { return viewport_; }
    PropertyEditor* propertyEditor() { return editor_; }
    QTreeWidget* objectTree() { return tree_; }
    // The live plots; null when the studio was built without Qt Charts.
    PlotPanel* plotPanel() { return plots_; }
    FrameExport* frameExport() { return &export_; }
    QProgressDialog* exportProgress() { return export_progress_; }
    QString messageText() const { return message_->text(); }
    QString timeText() const { return time_label_->text(); }
    // Selects an object in the tree (and so in the property editor).
    void select(const ObjectRef& ref);
    ObjectRef selected() const;
    // Edit > Add (an emitter goes to the selected fluid, or the first) and Remove (the
    // selected object); false, with the reason in the message bar, when refused.
    bool addObject(ObjectKind kind);
    bool removeSelected();
    // File > Export frames: frames 1..`frames` of the edited scene into `folder`, in
    // the background, with a progress dialog whose Cancel stops it.
    bool exportFrames(const QString& folder, int frames);

  protected:
    void closeEvent(QCloseEvent* e) override;

  private:
    static constexpr int kRefRole = Qt::UserRole;  // a tree item's object: (kind, index)
    void buildActions();
    void buildObjectActions(QMenu* edit, QToolBar* bar);
    void rebuildTree();
    void showMessage(const QString& text, bool error);
    bool maybeSave();
    void addRecent(const QString& path);
    void updateRecentMenu();
    void updateTitle();

    SceneDocument document_;
    Simulation simulation_;
    ViewportWidget* viewport_ = nullptr;
    QTreeWidget* tree_ = nullptr;
    PropertyEditor* editor_ = nullptr;
    QLabel* message_ = nullptr;
    QLabel* time_label_ = nullptr;
    QLabel* stage_label_ = nullptr;
    QMenu* recent_menu_ = nullptr;
    QAction* play_action_ = nullptr;
    PlotPanel* plots_ = nullptr;
    FrameExport export_;
    QProgressDialog* export_progress_ = nullptr;
};

}  // namespace tomato::studio
