#include "scene_document.h"

#include <QUndoCommand>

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
