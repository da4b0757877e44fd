#pragma once
// The property editor: the parameters of the object selected in the tree (the table of
// scene_properties.h), one field each. A value is checked by the scene validation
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
    // The field of a property (a QLineEdit or a QComboBox), object name "field:<label>",
    // and its error label, "error:<label>"; for the tests.
    QWidget* field(const std::string& label) const;
    QString errorText(const std::string& label) const;

  private:
    void rebuild();
    void refreshValues();
    void commit(const PropertySpec& spec, double value);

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
