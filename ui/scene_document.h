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

    // Every edit is one undo step that holds the scene before and after it, so that
    // undo gives back exactly what was there (a shape switch resets the fields of the
    // new shape; undo restores the old shape's).
    // Property `spec` of `ref` set to `value` (Real, Integer, Choice, Flag).
    void editProperty(const ObjectRef& ref, const PropertySpec& spec, double value);
    // The scene `after`, an edit of property `key` of `ref` named `text` in the undo
    // history (the property editor validates `after` before it asks).
    void editScene(const SceneDesc& after, const ObjectRef& ref, const QString& key,
                   const QString& text);
    // Adds an object of `kind` (an emitter to fluid `fluid`, scene_objects.h), or
    // removes `ref`; false, with the reason in `error`, when the scene would not
    // validate without it (a fluid's last emitter) or it cannot be added or removed.
    bool addObject(ObjectKind kind, int fluid, QString* error = nullptr);
    bool removeObject(const ObjectRef& ref, QString* error = nullptr);
    // Pins `vertex` of cloth `cloth`, or unpins it when it is pinned: an undoable edit
    // of the cloth's `pin` list (`pin corners` becomes the corners' indices).
    void togglePin(int cloth, int vertex);
    // Used by the undo commands: the scene as given, and what changed in it.
    void applyScene(const SceneDesc& scene, const ObjectRef& ref, const QString& key,
                    bool structural);

  Q_SIGNALS:
    void sceneReplaced();  // a new scene (open, reset)
    void propertyChanged(tomato::studio::ObjectRef ref, QString key);
    // Objects came or went (an add, a remove, or their undo); `focus` is the object to
    // show: the one added, or the one that came back.
    void structureChanged(tomato::studio::ObjectRef focus);
    void pathChanged(const QString& path);

  private:
    SceneDesc scene_;
    QString path_;
    QUndoStack undo_;
};

}  // namespace tomato::studio
