#pragma once
// The studio's window: the object tree and the property editor on the left, the
// viewport in the middle with a message bar above it, and the simulation controls
// (play/pause, step, reset, the simulated time) in the toolbar. Errors (a scene that
// does not parse, an instability) are shown in the message bar, never as a crash and
// never by replacing the open scene.
#include <QLabel>
#include <QMainWindow>
#include <QTreeWidget>

#include "property_editor.h"
#include "scene_document.h"
#include "simulation.h"
#include "viewport_widget.h"

class QAction;
class QMenu;

namespace tomato::studio {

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
    QString messageText() const { return message_->text(); }
    QString timeText() const { return time_label_->text(); }
    // Selects an object in the tree (and so in the property editor).
    void select(const ObjectRef& ref);

  protected:
    void closeEvent(QCloseEvent* e) override;

  private:
    void buildActions();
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
};

}  // namespace tomato::studio
