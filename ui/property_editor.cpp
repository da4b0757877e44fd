#include "property_editor.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QLineEdit>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "scene/scene_writer.h"

namespace tomato::studio {

PropertyEditor::PropertyEditor(SceneDocument* document, QWidget* parent)
    : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    title_ = new QLabel(this);
    title_->setStyleSheet("font-weight: bold");
    title_->setWordWrap(true);
    layout->addWidget(title_);
    auto* body = new QWidget(this);
    form_ = new QFormLayout(body);
    layout->addWidget(body);
    object_errors_ = new QLabel(this);
    object_errors_->setObjectName("object-errors");
    object_errors_->setStyleSheet("color: #b00020");
    object_errors_->setWordWrap(true);
    layout->addWidget(object_errors_);
    layout->addStretch();
    auto rebuildIfGone = [this] {
        if (!exists(document_->scene(), ref_)) ref_ = ObjectRef{};
        rebuild();
    };
    connect(document_, &SceneDocument::sceneReplaced, this, rebuildIfGone);
    connect(document_, &SceneDocument::structureChanged, this, rebuildIfGone);
    connect(document_, &SceneDocument::propertyChanged, this, [this] {
        // A shape or kind switch changes which properties apply: new rows then.
        if (applicable() != shown())
            rebuild();
        else
            refreshValues();
    });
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

QString PropertyEditor::objectErrorText() const { return object_errors_->text(); }

std::vector<const PropertySpec*> PropertyEditor::applicable() const {
    std::vector<const PropertySpec*> out;
    const SceneDesc& scene = document_->scene();
    if (!exists(scene, ref_)) return out;
    for (const PropertySpec& spec : propertiesOf(ref_.kind))
        if (spec.appliesTo(scene, ref_.index)) out.push_back(&spec);
    return out;
}

std::vector<const PropertySpec*> PropertyEditor::shown() const {
    std::vector<const PropertySpec*> out;
    for (const Row& r : rows_) out.push_back(r.spec);
    return out;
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
    object_errors_->clear();
    const SceneDesc& scene = document_->scene();
    if (!exists(scene, ref_)) {
        title_->setText("");
        return;
    }
    title_->setText(QString::fromStdString(displayName(scene, ref_)));
    for (const PropertySpec* spec : applicable()) addRow(*spec);
    refreshValues();
}

void PropertyEditor::addRow(const PropertySpec& spec) {
    const QString label = QString::fromStdString(spec.label);
    QWidget* field = nullptr;
    if (spec.type == PropertySpec::Type::Choice) {
        auto* box = new QComboBox;
        for (const auto& c : spec.choices) box->addItem(QString::fromStdString(c));
        connect(box, &QComboBox::activated, this,
                [this, &spec](int i) { commit(spec, static_cast<double>(i)); });
        field = box;
    } else if (spec.type == PropertySpec::Type::Flag) {
        auto* box = new QCheckBox;
        connect(box, &QCheckBox::clicked, this,
                [this, &spec](bool on) { commit(spec, on ? 1.0 : 0.0); });
        field = box;
    } else {
        auto* edit = new QLineEdit;
        connect(edit, &QLineEdit::editingFinished, this, [this, &spec, edit] {
            const QString text = edit->text().trimmed();
            if (spec.isText()) {
                commitText(spec, text.toStdString());
                return;
            }
            bool ok = false;
            const double v = text.toDouble(&ok);
            if (!ok || (spec.type == PropertySpec::Type::Integer && v != std::floor(v))) {
                showError(spec, spec.type == PropertySpec::Type::Integer ? "not a whole number"
                                                                         : "not a number");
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

void PropertyEditor::refreshValues() {
    const SceneDesc& scene = document_->scene();
    if (!exists(scene, ref_)) return;
    title_->setText(QString::fromStdString(displayName(scene, ref_)));
    for (Row& r : rows_) {
        if (auto* box = qobject_cast<QComboBox*>(r.field)) {
            box->setCurrentIndex(static_cast<int>(r.spec->get(scene, ref_.index)));
        } else if (auto* check = qobject_cast<QCheckBox*>(r.field)) {
            check->setChecked(r.spec->get(scene, ref_.index) != 0);
        } else if (auto* edit = qobject_cast<QLineEdit*>(r.field)) {
            edit->setText(QString::fromStdString(r.spec->isText()
                                                     ? r.spec->get_text(scene, ref_.index)
                                                     : formatReal(r.spec->get(scene, ref_.index))));
            edit->setStyleSheet("");
        }
        r.error->clear();
        r.error->setVisible(false);
    }
    object_errors_->clear();
}

void PropertyEditor::showError(const PropertySpec& spec, const QString& message) {
    for (Row& r : rows_)
        if (r.spec == &spec) {
            r.error->setText(message);
            r.error->setVisible(!message.isEmpty());
            r.field->setStyleSheet(message.isEmpty() ? "" : "background: #fde7ea");
        }
}

void PropertyEditor::commit(const PropertySpec& spec, double value) {
    SceneDesc candidate = document_->scene();
    spec.set(candidate, ref_.index, value);
    commitCandidate(spec, candidate);
}

void PropertyEditor::commitText(const PropertySpec& spec, const std::string& text) {
    SceneDesc candidate = document_->scene();
    const std::string wrong = spec.set_text(candidate, ref_.index, text);
    if (!wrong.empty()) {
        showError(spec, QString::fromStdString(wrong));
        return;
    }
    commitCandidate(spec, candidate);
}

void PropertyEditor::commitCandidate(const PropertySpec& spec, const SceneDesc& candidate) {
    // Validate the scene as it would be with the new value; take it only when clean.
    const FieldFindings findings = validateForEditor(candidate, ref_);
    QStringList mine, elsewhere;
    for (const auto& [key, message] : findings.by_key)
        (key == spec.key ? mine : elsewhere) << QString::fromStdString(message);
    // Findings about other objects count when this edit caused them (an emitter's
    // spacing that its fluid's radius no longer fits); those the scene had before
    // do not stop it.
    const FieldFindings before = validateForEditor(document_->scene(), ref_);
    for (const std::string& message : findings.other)
        if (std::find(before.other.begin(), before.other.end(), message) == before.other.end())
            elsewhere << QString::fromStdString(message);
    showError(spec, mine.join("\n"));
    object_errors_->setText(elsewhere.join("\n"));
    if (!mine.isEmpty() || !elsewhere.isEmpty()) {
        // Put back what the scene holds in a field that cannot show the refused value
        // as typed (a choice, a flag); a typed text stays for the user to fix.
        for (Row& r : rows_)
            if (r.spec == &spec) {
                const double v = spec.get ? spec.get(document_->scene(), ref_.index) : 0;
                if (auto* box = qobject_cast<QComboBox*>(r.field)) box->setCurrentIndex(int(v));
                if (auto* check = qobject_cast<QCheckBox*>(r.field)) check->setChecked(v != 0);
            }
        return;
    }
    document_->editScene(
        candidate, ref_, QString::fromStdString(spec.key),
        QString::fromStdString(displayName(document_->scene(), ref_) + " " + spec.label));
}

}  // namespace tomato::studio
