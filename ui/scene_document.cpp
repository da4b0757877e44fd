#include "scene_document.h"

#include <QUndoCommand>
#include <algorithm>

#include "io/atomic_file.h"
#include "scene/scene_parser.h"
#include "scene/scene_validation.h"
#include "scene/scene_writer.h"
#include "scene_objects.h"

namespace tomato::studio {

namespace {

// One edit: the scene before and after it. Merges nothing, so each edit is one undo
// step.
class SceneEditCommand : public QUndoCommand {
  public:
    struct Change {
        ObjectRef ref;  // what the edit is about (after it, for redo; before, for undo)
        QString key;
        bool structural = false;
    };
    SceneEditCommand(SceneDocument* doc, SceneDesc before, SceneDesc after, Change undo_focus,
                     Change redo_focus, const QString& text)
        : doc_(doc),
          before_(std::move(before)),
          after_(std::move(after)),
          undo_(std::move(undo_focus)),
          redo_(std::move(redo_focus)) {
        setText(text);
    }
    void redo() override { doc_->applyScene(after_, redo_.ref, redo_.key, redo_.structural); }
    void undo() override { doc_->applyScene(before_, undo_.ref, undo_.key, undo_.structural); }

  private:
    SceneDocument* doc_;
    SceneDesc before_, after_;
    Change undo_, redo_;
};

}  // namespace

SceneDocument::SceneDocument(QObject* parent) : QObject(parent) {}

bool SceneDocument::open(const QString& path, QString* error) {
    SceneParseOptions options;
    options.accept_unavailable = true;  // keep what this build cannot run yet: we save it
    try {
        SceneDesc s = parseSceneFile(path.toStdString(), options);
        scene_ = std::move(s);
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
    path_ = path;
    undo_.clear();
    Q_EMIT pathChanged(path_);
    Q_EMIT sceneReplaced();
    return true;
}

bool SceneDocument::save(QString* error) {
    if (path_.isEmpty()) {
        if (error) *error = "the scene has no file yet: use Save As";
        return false;
    }
    return saveAs(path_, error);
}

bool SceneDocument::saveAs(const QString& path, QString* error) {
    try {
        const std::string text = writeScene(scene_);
        io::writeFileAtomically(path.toStdString(), [&](std::ostream& os) { os << text; });
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
    if (path != path_) {
        path_ = path;
        scene_.source_file = path.toStdString();
        Q_EMIT pathChanged(path_);
    }
    undo_.setClean();
    return true;
}

void SceneDocument::reset(const SceneDesc& scene) {
    scene_ = scene;
    path_.clear();
    undo_.clear();
    Q_EMIT pathChanged(path_);
    Q_EMIT sceneReplaced();
}

void SceneDocument::editProperty(const ObjectRef& ref, const PropertySpec& spec, double value) {
    if (!exists(scene_, ref) || !spec.get) return;
    if (spec.get(scene_, ref.index) == value) return;
    SceneDesc after = scene_;
    spec.set(after, ref.index, value);
    editScene(after, ref, QString::fromStdString(spec.key),
              QString::fromStdString(displayName(scene_, ref) + " " + spec.label));
}

void SceneDocument::editScene(const SceneDesc& after, const ObjectRef& ref, const QString& key,
                              const QString& text) {
    if (after == scene_) return;
    const SceneEditCommand::Change change{ref, key, false};
    undo_.push(new SceneEditCommand(this, scene_, after, change, change, text));
}

void SceneDocument::applyScene(const SceneDesc& scene, const ObjectRef& ref, const QString& key,
                               bool structural) {
    const std::string file = scene_.source_file;
    scene_ = scene;
    scene_.source_file = file;  // a Save As between the edit and its undo keeps its file
    if (structural)
        Q_EMIT structureChanged(ref);
    else
        Q_EMIT propertyChanged(ref, key);
}

namespace {
// The scene validation's verdict on a candidate, as one message; empty when clean.
QString problems(const SceneDesc& s) {
    QStringList out;
    for (const Diagnostic& d : validateScene(s, Unavailable::Accept))
        out << QString::fromStdString(d.message);
    return out.join("\n");
}
}  // namespace

bool SceneDocument::addObject(ObjectKind kind, int fluid, QString* error) {
    SceneDesc after = scene_;
    const ObjectRef added = studio::addObject(after, kind, fluid);
    if (added.kind != kind) {
        if (error) *error = "objects of this kind cannot be added";
        return false;
    }
    if (const QString p = problems(after); !p.isEmpty()) {
        if (error) *error = p;
        return false;
    }
    const QString what = QString::fromStdString(displayName(after, added));
    undo_.push(new SceneEditCommand(this, scene_, after, {ObjectRef{}, {}, true}, {added, {}, true},
                                    "add " + what));
    return true;
}

bool SceneDocument::removeObject(const ObjectRef& ref, QString* error) {
    SceneDesc after = scene_;
    if (!exists(scene_, ref) || !studio::removeObject(after, ref)) {
        if (error) *error = "this object cannot be removed";
        return false;
    }
    const QString what = QString::fromStdString(displayName(scene_, ref));
    if (const QString p = problems(after); !p.isEmpty()) {
        if (error) *error = what + " cannot be removed: " + p;
        return false;
    }
    undo_.push(new SceneEditCommand(this, scene_, after, {ref, {}, true}, {ObjectRef{}, {}, true},
                                    "remove " + what));
    return true;
}

void SceneDocument::togglePin(int cloth, int vertex) {
    if (cloth < 0 || cloth >= int(scene_.cloths.size()) || vertex < 0) return;
    const ClothDesc& c = scene_.cloths[cloth];
    std::vector<int> pins;
    if (c.pin_mode == PinMode::Indices) pins = c.pins;
    if (c.pin_mode == PinMode::Corners && c.shape == ClothShape::Grid) {
        const int nx = c.grid_nx, ny = c.grid_ny;  // vertex (i, j) is i + nx j
        pins = {0, nx - 1, nx * (ny - 1), nx * ny - 1};
    }
    const auto it = std::find(pins.begin(), pins.end(), vertex);
    const bool pin = it == pins.end();
    if (pin)
        pins.push_back(vertex);
    else
        pins.erase(it);
    SceneDesc after = scene_;
    after.cloths[cloth].pin_mode = pins.empty() ? PinMode::None : PinMode::Indices;
    after.cloths[cloth].pins = pins;
    const ObjectRef ref{ObjectKind::Cloth, cloth};
    editScene(after, ref, "pin",
              QString("%1 vertex %2 of %3")
                  .arg(pin ? "pin" : "unpin")
                  .arg(vertex)
                  .arg(QString::fromStdString(displayName(scene_, ref))));
}

}  // namespace tomato::studio
