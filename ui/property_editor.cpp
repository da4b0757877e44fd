#include "property_editor.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLineEdit>
#include <QVBoxLayout>
#include <cmath>

#include "scene/scene_writer.h"

namespace tomato::studio {

PropertyEditor::PropertyEditor(SceneDocument* document, QWidget* parent)
    : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    title_ = new QLabel(this);
    title_->setStyleSheet("font-weight: bold");
    layout->addWidget(title_);
    auto* body = new QWidget(this);
    form_ = new QFormLayout(body);
    layout->addWidget(body);
    object_errors_ = new QLabel(this);
    object_errors_->setStyleSheet("color: #b00020");
    object_errors_->setWordWrap(true);
    layout->addWidget(object_errors_);
    layout->addStretch();
    connect(document_, &SceneDocument::sceneReplaced, this, [this] {
        if (!exists(document_->scene(), ref_)) ref_ = ObjectRef{};
        rebuild();
    });
    connect(document_, &SceneDocument::propertyChanged, this, [this] { refreshValues(); });
    rebuild();
}

void PropertyEditor::showObject(const ObjectRef& ref) {
    ref_ = ref;
    rebuild();
}

QWidget* PropertyEditor::field(const std::string& label) const {
    for (const Row& r : rows_)
        if (r.spec->label == label) return r.field;
    return nullptr;
}

QString PropertyEditor::errorText(const std::string& label) const {
    for (const Row& r : rows_)
        if (r.spec->label == label) return r.error->text();
    return {};
}

void PropertyEditor::rebuild() {
    // The old fields go later, not now: one of them may be the sender of the signal
    // that led here (a focus change ends an edit). Disconnected first, so that such a
    // late signal cannot apply a field of one object to another.
    while (form_->rowCount() > 0) {
        const QFormLayout::TakeRowResult row = form_->takeRow(0);
        for (QLayoutItem* item : {row.labelItem, row.fieldItem}) {
            if (!item) continue;
            if (QWidget* w = item->widget()) {
                w->hide();
                w->deleteLater();
            }
            delete item;
        }
    }
    for (const Row& r : rows_) QObject::disconnect(r.field, nullptr, this, nullptr);
    rows_.clear();
    const SceneDesc& scene = document_->scene();
    if (!exists(scene, ref_)) {
        title_->setText("");
        return;
    }
    title_->setText(QString::fromStdString(displayName(scene, ref_)));
    const auto& specs = propertiesOf(ref_.kind);
    if (specs.empty())
        title_->setText(title_->text() + " (its properties cannot be edited here yet)");
    for (const PropertySpec& spec : specs) {
        const QString label = QString::fromStdString(spec.label);
        QWidget* field = nullptr;
        if (spec.type == PropertySpec::Type::Choice) {
            auto* box = new QComboBox;
            for (const auto& c : spec.choices) box->addItem(QString::fromStdString(c));
            connect(box, &QComboBox::activated, this,
                    [this, &spec](int i) { commit(spec, static_cast<double>(i)); });
            field = box;
        } else {
            auto* edit = new QLineEdit;
            connect(edit, &QLineEdit::editingFinished, this, [this, &spec, edit] {
                bool ok = false;
                const double v = edit->text().trimmed().toDouble(&ok);
                if (!ok || (spec.type == PropertySpec::Type::Integer && v != std::floor(v))) {
                    for (Row& r : rows_)
                        if (r.spec == &spec) {
                            r.error->setText(spec.type == PropertySpec::Type::Integer
                                                 ? "not a whole number"
                                                 : "not a number");
                            r.error->setVisible(true);
                            edit->setStyleSheet("background: #fde7ea");
                        }
                    return;
                }
                commit(spec, v);
            });
            field = edit;
        }
        field->setObjectName("field:" + label);
        auto* error = new QLabel;
        error->setObjectName("error:" + label);
        error->setStyleSheet("color: #b00020");
        error->setWordWrap(true);
        error->setVisible(false);
        auto* cell = new QWidget;
        auto* v = new QVBoxLayout(cell);
        v->setContentsMargins(0, 0, 0, 0);
        v->setSpacing(1);
        v->addWidget(field);
        v->addWidget(error);
        form_->addRow(label, cell);
        rows_.push_back(Row{&spec, field, error});
    }
    refreshValues();
}

void PropertyEditor::refreshValues() {
    const SceneDesc& scene = document_->scene();
    if (!exists(scene, ref_)) return;
    for (Row& r : rows_) {
        const double v = r.spec->get(scene, ref_.index);
        if (auto* box = qobject_cast<QComboBox*>(r.field)) {
            box->setCurrentIndex(static_cast<int>(v));
        } else if (auto* edit = qobject_cast<QLineEdit*>(r.field)) {
            edit->setText(QString::fromStdString(formatReal(v)));
            edit->setStyleSheet("");
        }
        r.error->clear();
        r.error->setVisible(false);
    }
    object_errors_->clear();
}

void PropertyEditor::commit(const PropertySpec& spec, double value) {
    // Validate the scene as it would be with the new value; take it only when clean.
    SceneDesc candidate = document_->scene();
    spec.set(candidate, ref_.index, value);
    const FieldFindings findings = validateForEditor(candidate, ref_);
    QStringList mine, elsewhere;
    for (const auto& [key, message] : findings.by_key)
        if (key == spec.key)
            mine << QString::fromStdString(message);
        else
            elsewhere << QString::fromStdString(message);
    for (Row& r : rows_)
        if (r.spec == &spec) {
            r.error->setText(mine.join("\n"));
            r.error->setVisible(!mine.isEmpty());
            r.field->setStyleSheet(mine.isEmpty() ? "" : "background: #fde7ea");
        }
    object_errors_->setText(elsewhere.join("\n"));
    if (!mine.isEmpty() || !elsewhere.isEmpty()) return;
    document_->editProperty(ref_, spec, value);
}

}  // namespace tomato::studio
