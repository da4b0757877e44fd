#pragma once
// The property editor: the parameters of the object selected in the tree (the table of
// scene_properties.h) that apply to it as it is (a box's min, not a plane's normal), one
// field each: a line for numbers, texts and vectors ("x y z"), a list for choices, a
// box for flags. A value is checked by the scene validation
// before it is taken: an invalid one stays in its field, marked, with the validation's
// message under it, and the scene is not changed. A valid one becomes an undoable edit
// of the document.
#include <QLabel>
#include <QWidget>
#include <map>

#include "scene_document.h"

class QFormLayout;

namespace tomato::studio {

class PropertyEditor : public QWidget {
    Q_OBJECT
  public:
    PropertyEditor(SceneDocument* document, QWidget* parent = nullptr);

    void showObject(const ObjectRef& ref);
    const ObjectRef& object() const { return ref_; }
    // The field of a property (a QLineEdit, QComboBox or QCheckBox), object name "field:<label>",
    // and its error label, "error:<label>"; for the tests.
    QWidget* field(const std::string& label) const;
    QString errorText(const std::string& label) const;
    // What validation found about the rest of the object or the scene, for the tests.
    QString objectErrorText() const;

  private:
    void rebuild();
    void addRow(const PropertySpec& spec);
    void refreshValues();
    // The properties that apply to the object now, and those with a row.
    std::vector<const PropertySpec*> applicable() const;
    std::vector<const PropertySpec*> shown() const;
    void showError(const PropertySpec& spec, const QString& message);
    void commit(const PropertySpec& spec, double value);
    void commitText(const PropertySpec& spec, const std::string& text);
    void commitCandidate(const PropertySpec& spec, const SceneDesc& candidate);

    SceneDocument* document_;
    ObjectRef ref_;
    QFormLayout* form_ = nullptr;
    QLabel* title_ = nullptr;
    QLabel* object_errors_ = nullptr;
    struct Row {
        const PropertySpec* spec;
        QWidget* field;
        QLabel* error;
    };
    std::vector<Row> rows_;
};

}  // namespace tomato::studio
