#pragma once
// The scene the studio edits: a SceneDesc, the file it came from, and the undo stack
// every edit goes through. Opening parses the whole file first and replaces the scene
// only when it parsed and validated, so a broken file never replaces the open scene;
// saving writes through the scene writer atomically (io/atomic_file.h), so a failed
// save never leaves the user's file half-written.
#include <QObject>
#include <QString>
#include <QUndoStack>

#include "scene/scene_desc.h"
#include "scene_properties.h"

namespace tomato::studio {

class SceneDocument : public QObject {
    Q_OBJECT
  public:
    explicit SceneDocument(QObject* parent = nullptr);

    const SceneDesc& scene() const { return scene_; }
    const QString& path() const { return path_; }
    QUndoStack* undoStack() { return &undo_; }
    bool isModified() const { return !undo_.isClean(); }

    // false, with every diagnostic in `error`, when the file does not parse or validate;
    // the open scene is then left as it was.
    bool open(const QString& path, QString* error);
    bool save(QString* error);
    bool saveAs(const QString& path, QString* error);
    // An untitled scene (File > New, and the studio's start without a file).
    void reset(const SceneDesc& scene);

    // Pushes an undoable edit of property `spec` of `ref` (an entry of propertiesOf).
    void editProperty(const ObjectRef& ref, const PropertySpec& spec, double value);
    // Used by the undo commands: sets the value and says so.
    void applyProperty(const ObjectRef& ref, const PropertySpec& spec, double value);
    // Pins `vertex` of cloth `cloth`, or unpins it when it is pinned: an undoable edit
    // of the cloth's `pin` list (`pin corners` becomes the corners' indices).
    void togglePin(int cloth, int vertex);
    // Used by the undo commands: the cloth's pins as given.
    void applyPins(int cloth, PinMode mode, const std::vector<int>& pins);

  Q_SIGNALS:
    void sceneReplaced();  // a new scene (open, reset)
    void propertyChanged(tomato::studio::ObjectRef ref, QString key);
    void pathChanged(const QString& path);

  private:
    SceneDesc scene_;
    QString path_;
    QUndoStack undo_;
};

}  // namespace tomato::studio
