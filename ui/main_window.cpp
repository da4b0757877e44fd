#include "main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressDialog>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>

#include "property_tables.h"
#include "scene_objects.h"
#ifdef TOMATO_STUDIO_CHARTS
#include "plot_panel.h"
#endif

namespace tomato::studio {

namespace {
constexpr int kMaxRecent = 8;
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    auto* central = new QWidget(this);
    auto* layout = new QVBoxLayout(central);
    layout->setContentsMargins(0, 0, 0, 0);
    message_ = new QLabel(central);
    message_->setObjectName("message");
    message_->setWordWrap(true);
    message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    message_->setVisible(false);
    layout->addWidget(message_);
    viewport_ = new ViewportWidget(&simulation_, central);
    layout->addWidget(viewport_, 1);
    setCentralWidget(central);

    auto* dock = new QDockWidget("Scene", this);
    dock->setObjectName("scene-dock");
    auto* split = new QSplitter(Qt::Vertical, dock);
    tree_ = new QTreeWidget(split);
    tree_->setHeaderHidden(true);
    editor_ = new PropertyEditor(&document_);
    // A cloth has some thirty parameters: they scroll, the window keeps its size.
    auto* scroll = new QScrollArea(split);
    scroll->setWidget(editor_);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setMinimumWidth(310);  // labels and fields side by side, with the scroll bar
    split->addWidget(tree_);
    split->addWidget(scroll);
    split->setStretchFactor(1, 2);
    dock->setWidget(split);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
#ifdef TOMATO_STUDIO_CHARTS
    auto* plot_dock = new QDockWidget("Plots", this);
    plot_dock->setObjectName("plot-dock");
    plots_ = new PlotPanel(&simulation_, plot_dock);
    plots_->setMinimumHeight(150);
    plot_dock->setWidget(plots_);
    addDockWidget(Qt::BottomDockWidgetArea, plot_dock);
    resizeDocks({plot_dock}, {190}, Qt::Vertical);  // the viewport keeps most of the height
#endif

    buildActions();
    connect(tree_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        if (!item || !item->data(0, kRefRole).isValid()) return;
        const QPoint p = item->data(0, kRefRole).toPoint();
        editor_->showObject(ObjectRef{static_cast<ObjectKind>(p.x()), p.y()});
    });
    connect(&document_, &SceneDocument::sceneReplaced, this, [this] {
        rebuildTree();
        viewport_->frameOnNextLoad();
        simulation_.load(document_.scene());
        updateTitle();
    });
    // Every change of the scene restarts the simulation from frame 0 with the edited
    // scene (docs/studio.md): what plays is always what the file would run.
    connect(&document_, &SceneDocument::propertyChanged, this, [this](ObjectRef ref) {
        simulation_.load(document_.scene());
        // A name shown in the tree may have changed with it (an emitter's kind).
        for (QTreeWidgetItemIterator it(tree_); *it; ++it)
            if ((*it)->data(0, kRefRole).toPoint() == QPoint(static_cast<int>(ref.kind), ref.index))
                (*it)->setText(0, QString::fromStdString(displayName(document_.scene(), ref)));
    });
    connect(&document_, &SceneDocument::structureChanged, this, [this](ObjectRef focus) {
        rebuildTree();
        select(exists(document_.scene(), focus) ? focus : ObjectRef{});
        simulation_.load(document_.scene());
    });
    connect(&document_, &SceneDocument::pathChanged, this, [this] { updateTitle(); });
    connect(document_.undoStack(), &QUndoStack::cleanChanged, this, [this] { updateTitle(); });
    connect(&simulation_, &Simulation::frameDone, this, [this](int frame, double time) {
        const SceneDesc& s = document_.scene();
        time_label_->setText(QString("t = %1 s   frame %2 / %3")
                                 .arg(time, 0, 'f', 3)
                                 .arg(frame)
                                 .arg(s.frameCount()));
        stage_label_->setText(simulation_.stageText());
    });
    connect(&simulation_, &Simulation::failed, this,
            [this](const QString& m) { showMessage(m, true); });
    connect(&simulation_, &Simulation::loaded, this, [this] {
        if (message_->property("kind").toString() == "simulation") showMessage({}, false);
    });
    connect(&simulation_, &Simulation::playingChanged, this,
            [this](bool playing) { play_action_->setText(playing ? "Pause" : "Play"); });
    connect(viewport_, &ViewportWidget::pinToggleRequested, &document_, &SceneDocument::togglePin);
    connect(viewport_, &ViewportWidget::message, this,
            [this](const QString& m) { statusBar()->showMessage(m, 4000); });

    SceneDesc untitled;
    untitled.name = "untitled";
    document_.reset(untitled);
    resize(1200, 760);
}

void MainWindow::buildActions() {
    QMenu* file = menuBar()->addMenu("&File");
    file->addAction("&Open...", QKeySequence::Open, this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, "Open a scene", QString(), "Scenes (*.tomato)");
        if (!path.isEmpty()) openFile(path);
    });
    recent_menu_ = file->addMenu("Open &recent");
    file->addAction("&Save", QKeySequence::Save, this, [this] { save(); });
    file->addAction("Save &as...", QKeySequence::SaveAs, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, "Save the scene", document_.path(),
                                                          "Scenes (*.tomato)");
        if (!path.isEmpty()) saveAs(path);
    });
    file->addSeparator();
    file->addAction("&Export frames...", this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, "Export frames into");
        if (folder.isEmpty()) return;
        bool ok = false;
        const int n = document_.scene().frameCount();
        const int frames =
            QInputDialog::getInt(this, "Export frames", "Frames to export:", n, 1, n, 1, &ok);
        if (ok) exportFrames(folder, frames);
    });
    file->addSeparator();
    file->addAction("&Quit", QKeySequence::Quit, this, [this] { close(); });

    QMenu* edit = menuBar()->addMenu("&Edit");
    QAction* undo = document_.undoStack()->createUndoAction(this, "&Undo");
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = document_.undoStack()->createRedoAction(this, "&Redo");
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);

    QMenu* sim = menuBar()->addMenu("&Simulation");
    play_action_ = sim->addAction("Play", Qt::Key_Space, this, [this] {
        if (simulation_.isPlaying())
            simulation_.pause();
        else
            simulation_.play();
    });
    QAction* step = sim->addAction("Step", Qt::Key_Period, this, [this] { simulation_.step(); });
    QAction* reset = sim->addAction("Reset", Qt::Key_Home, this, [this] { simulation_.reset(); });
    QAction* frame =
        sim->addAction("Frame the scene", Qt::Key_F, this, [this] { viewport_->frameScene(); });

    QMenu* view = menuBar()->addMenu("&View");
    auto modes = [&](const QString& title, const QStringList& names, auto apply) {
        QMenu* m = view->addMenu(title);
        auto* group = new QActionGroup(m);
        for (int i = 0; i < names.size(); ++i) {
            QAction* a = m->addAction(names[i], this, [apply, i] { apply(i); });
            a->setCheckable(true);
            a->setChecked(i == 0);
            group->addAction(a);
        }
    };
    QStringList display;
    for (const char* name : kDisplayModeNames) display << name;
    modes("Display", display,
          [this](int i) { viewport_->setDisplayMode(static_cast<DisplayMode>(i)); });
    modes("Particle colour", {"speed", "density", "pressure"},
          [this](int i) { viewport_->setParticleColor(static_cast<ParticleColor>(i)); });

    QToolBar* bar = addToolBar("Simulation");
    bar->setObjectName("simulation-toolbar");
    bar->addAction(play_action_);
    bar->addAction(step);
    bar->addAction(reset);
    bar->addAction(frame);
    bar->addSeparator();
    bar->addAction(undo);
    bar->addAction(redo);
    bar->addSeparator();
    buildObjectActions(edit, bar);
    bar->addSeparator();
    time_label_ = new QLabel("t = 0.000 s", bar);
    time_label_->setObjectName("time");
    bar->addWidget(time_label_);
    stage_label_ = new QLabel(this);
    stage_label_->setObjectName("stages");
    statusBar()->addPermanentWidget(stage_label_);
    updateRecentMenu();
}

void MainWindow::select(const ObjectRef& ref) {
    for (QTreeWidgetItemIterator it(tree_); *it; ++it) {
        const QVariant v = (*it)->data(0, kRefRole);
        if (v.isValid() && v.toPoint() == QPoint(static_cast<int>(ref.kind), ref.index)) {
            tree_->setCurrentItem(*it);
            return;
        }
    }
}

void MainWindow::rebuildTree() {
    tree_->clear();
    const SceneDesc& s = document_.scene();
    auto item = [&](QTreeWidgetItem* parent, const ObjectRef& ref) {
        auto* i = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(tree_);
        i->setText(0, QString::fromStdString(displayName(s, ref)));
        i->setData(0, kRefRole, QPoint(static_cast<int>(ref.kind), ref.index));
        return i;
    };
    auto group = [&](const QString& name, ObjectKind kind, int count) {
        auto* g = new QTreeWidgetItem(tree_);
        g->setText(0, QString("%1 (%2)").arg(name).arg(count));
        for (int i = 0; i < count; ++i) item(g, ObjectRef{kind, i});
        g->setExpanded(true);
    };
    item(nullptr, ObjectRef{ObjectKind::Scene, 0});
    group("Cloths", ObjectKind::Cloth, int(s.cloths.size()));
    {
        // Fluids, each with its emitters under it.
        auto* g = new QTreeWidgetItem(tree_);
        g->setText(0, QString("Fluids (%1)").arg(s.fluids.size()));
        int flat = 0;
        for (int f = 0; f < int(s.fluids.size()); ++f) {
            QTreeWidgetItem* fi = item(g, ObjectRef{ObjectKind::Fluid, f});
            for (std::size_t e = 0; e < s.fluids[f].emitters.size(); ++e)
                item(fi, ObjectRef{ObjectKind::Emitter, flat++});
            fi->setExpanded(true);
        }
        g->setExpanded(true);
    }
    group("Obstacles", ObjectKind::Obstacle, int(s.obstacles.size()));
    if (s.camera) item(nullptr, ObjectRef{ObjectKind::Camera, 0});
    group("Lights", ObjectKind::Light, int(s.lights.size()));
    item(nullptr, ObjectRef{ObjectKind::Output, 0});
    select(s.cloths.empty() ? ObjectRef{} : ObjectRef{ObjectKind::Cloth, 0});
}

void MainWindow::showMessage(const QString& text, bool error) {
    message_->setText(text);
    message_->setStyleSheet(error ? "background: #fde7ea; color: #7a0010; padding: 6px"
                                  : "background: #e8f0fe; padding: 6px");
    message_->setProperty("kind", "simulation");
    message_->setVisible(!text.isEmpty());
}

bool MainWindow::openFile(const QString& path) {
    if (!maybeSave()) return false;
    QString error;
    if (!document_.open(path, &error)) {
        showMessage(QString("%1 was not opened; the open scene is kept.\n%2").arg(path, error),
                    true);
        message_->setProperty("kind", "file");
        return false;
    }
    showMessage({}, false);
    addRecent(QFileInfo(path).absoluteFilePath());
    return true;
}

bool MainWindow::save() {
    if (document_.path().isEmpty()) {
        const QString path =
            QFileDialog::getSaveFileName(this, "Save the scene", QString(), "Scenes (*.tomato)");
        return !path.isEmpty() && saveAs(path);
    }
    return saveAs(document_.path());
}

bool MainWindow::saveAs(const QString& path) {
    QString error;
    if (!document_.saveAs(path, &error)) {
        showMessage(QString("%1 was not saved: %2").arg(path, error), true);
        message_->setProperty("kind", "file");
        return false;
    }
    addRecent(QFileInfo(path).absoluteFilePath());
    statusBar()->showMessage("saved " + path, 4000);
    return true;
}

bool MainWindow::maybeSave() {
    if (!document_.isModified()) return true;
    const auto answer =
        QMessageBox::question(this, "Unsaved changes",
                              QString("The scene \"%1\" has unsaved changes. Save them?")
                                  .arg(QString::fromStdString(document_.scene().name)),
                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Save) return save();
    return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (maybeSave())
        e->accept();
    else
        e->ignore();
}

void MainWindow::addRecent(const QString& path) {
    QSettings settings;
    QStringList files = settings.value("recentFiles").toStringList();
    files.removeAll(path);
    files.prepend(path);
    while (files.size() > kMaxRecent) files.removeLast();
    settings.setValue("recentFiles", files);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    recent_menu_->clear();
    const QStringList files = QSettings().value("recentFiles").toStringList();
    for (const QString& f : files) recent_menu_->addAction(f, this, [this, f] { openFile(f); });
    recent_menu_->setEnabled(!files.isEmpty());
}

void MainWindow::updateTitle() {
    const QString name =
        document_.path().isEmpty() ? "untitled" : QFileInfo(document_.path()).fileName();
    setWindowTitle(name + "[*] - tomato-studio");
    setWindowModified(document_.isModified());
}

}  // namespace tomato::studio
