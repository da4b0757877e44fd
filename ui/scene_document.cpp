#include "scene_document.h"

#include <QUndoCommand>
#include <algorithm>

#include "io/atomic_file.h"
#include "scene/scene_parser.h"
#include "scene/scene_writer.h"

namespace tomato::studio {

namespace {

// One edit of one property; merges nothing, so each edit is one undo step.
class SetPropertyCommand : public QUndoCommand {
  public:
    SetPropertyCommand(SceneDocument* doc, ObjectRef ref, const PropertySpec& spec, double before,
                       double after)
        : doc_(doc), ref_(ref), spec_(spec), before_(before), after_(after) {
        setText(QString::fromStdString(displayName(doc->scene(), ref) + " " + spec.label));
    }
    void redo() override { doc_->applyProperty(ref_, spec_, after_); }
    void undo() override { doc_->applyProperty(ref_, spec_, before_); }

  private:
    SceneDocument* doc_;
    ObjectRef ref_;
    const PropertySpec& spec_;  // an entry of the static propertiesOf table
    double before_, after_;
};

// One change of a cloth's pins.
class SetPinsCommand : public QUndoCommand {
  public:
    struct Pins {
        PinMode mode;
        std::vector<int> pins;
    };
    SetPinsCommand(SceneDocument* doc, int cloth, Pins before, Pins after, const QString& text)
        : doc_(doc), cloth_(cloth), before_(std::move(before)), after_(std::move(after)) {
        setText(text);
    }
    void redo() override { doc_->applyPins(cloth_, after_.mode, after_.pins); }
    void undo() override { doc_->applyPins(cloth_, before_.mode, before_.pins); }

  private:
    SceneDocument* doc_;
    int cloth_;
    Pins before_, after_;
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
    if (!exists(scene_, ref)) return;
    const double before = spec.get(scene_, ref.index);
    if (before == value) return;
    undo_.push(new SetPropertyCommand(this, ref, spec, before, value));
}

void SceneDocument::applyProperty(const ObjectRef& ref, const PropertySpec& spec, double value) {
    if (!exists(scene_, ref)) return;
    spec.set(scene_, ref.index, value);
    Q_EMIT propertyChanged(ref, QString::fromStdString(spec.key));
}

}  // namespace tomato::studio

namespace tomato::studio {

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
    SetPinsCommand::Pins before{c.pin_mode, c.pins};
    SetPinsCommand::Pins after{pins.empty() ? PinMode::None : PinMode::Indices, pins};
    const QString text =
        QString("%1 vertex %2 of %3")
            .arg(pin ? "pin" : "unpin")
            .arg(vertex)
            .arg(QString::fromStdString(displayName(scene_, ObjectRef{ObjectKind::Cloth, cloth})));
    undo_.push(new SetPinsCommand(this, cloth, std::move(before), std::move(after), text));
}

void SceneDocument::applyPins(int cloth, PinMode mode, const std::vector<int>& pins) {
    if (cloth < 0 || cloth >= int(scene_.cloths.size())) return;
    scene_.cloths[cloth].pin_mode = mode;
    scene_.cloths[cloth].pins = pins;
    Q_EMIT propertyChanged(ObjectRef{ObjectKind::Cloth, cloth}, "pin");
}

}  // namespace tomato::studio
