// The window's object commands: Edit > Add and Remove, the toolbar's Add and Remove,
// the tree's context menu (scene_objects.h makes the objects, the document the edits),
// and File > Export frames with its progress dialog (frame_export.h).
#include <QMenu>
#include <QProgressDialog>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <algorithm>

#include "main_window.h"
#include "property_tables.h"

namespace tomato::studio {

void MainWindow::buildObjectActions(QMenu* edit, QToolBar* bar) {
    edit->addSeparator();
    QMenu* add = edit->addMenu("&Add");
    const std::pair<const char*, ObjectKind> kinds[] = {
        {"&Cloth", ObjectKind::Cloth},
        {"&Fluid", ObjectKind::Fluid},
        {"&Emitter (to the fluid)", ObjectKind::Emitter},
        {"&Obstacle", ObjectKind::Obstacle},
        {"&Light", ObjectKind::Light}};
    for (const auto& [name, kind] : kinds)
        add->addAction(name, this, [this, kind = kind] { addObject(kind); });
    QAction* remove =
        edit->addAction("&Remove", QKeySequence::Delete, this, [this] { removeSelected(); });
    QAction* add_action = bar->addAction("Add");
    add_action->setMenu(add);
    if (auto* button = qobject_cast<QToolButton*>(bar->widgetForAction(add_action)))
        button->setPopupMode(QToolButton::InstantPopup);  // a click opens the list
    bar->addAction(remove);
    // The context menu of the tree: the same.
    tree_->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(tree_, &QTreeWidget::customContextMenuRequested, this, [this, add, remove](QPoint at) {
        QMenu menu;
        menu.addMenu(add);
        menu.addAction(remove);
        menu.exec(tree_->viewport()->mapToGlobal(at));
    });
}

ObjectRef MainWindow::selected() const {
    const QTreeWidgetItem* item = tree_->currentItem();
    if (!item || !item->data(0, kRefRole).isValid()) return {};
    const QPoint p = item->data(0, kRefRole).toPoint();
    return ObjectRef{static_cast<ObjectKind>(p.x()), p.y()};
}

bool MainWindow::addObject(ObjectKind kind) {
    // An emitter goes to the selected fluid (or the fluid of the selected emitter).
    int fluid = 0;
    const ObjectRef sel = selected();
    if (sel.kind == ObjectKind::Fluid) fluid = sel.index;
    int e = 0;
    if (sel.kind == ObjectKind::Emitter) locateEmitter(document_.scene(), sel.index, fluid, e);
    QString error;
    if (!document_.addObject(kind, fluid, &error)) {
        showMessage("nothing added: " + error, true);
        return false;
    }
    return true;
}

bool MainWindow::removeSelected() {
    QString error;
    if (!document_.removeObject(selected(), &error)) {
        showMessage(error, true);
        return false;
    }
    return true;
}

bool MainWindow::exportFrames(const QString& folder, int frames) {
    if (!export_.start(document_.scene(), folder, frames)) {
        showMessage("an export is under way", true);
        return false;
    }
    if (!export_progress_) {
        export_progress_ = new QProgressDialog("Exporting frames...", "Cancel", 0, 1, this);
        export_progress_->setWindowTitle("Export");
        export_progress_->setWindowModality(Qt::NonModal);
        export_progress_->setAutoClose(false);
        export_progress_->setAutoReset(false);
        connect(export_progress_, &QProgressDialog::canceled, &export_, &FrameExport::cancel);
        connect(&export_, &FrameExport::progress, export_progress_, [this](int done, int total) {
            export_progress_->setMaximum(total);
            export_progress_->setValue(done);
            export_progress_->setLabelText(
                QString("Exporting frame %1 of %2").arg(done).arg(total));
        });
        connect(&export_, &FrameExport::finished, this,
                [this](bool ok, bool, const QString& message) {
                    export_progress_->hide();
                    if (ok)
                        statusBar()->showMessage(message, 6000);
                    else
                        showMessage(message, false);
                });
    }
    export_progress_->setMaximum(std::max(1, std::min(frames, document_.scene().frameCount())));
    export_progress_->setValue(0);
    export_progress_->setLabelText(QString("Exporting into %1").arg(folder));
    export_progress_->show();
    return true;
}

}  // namespace tomato::studio
