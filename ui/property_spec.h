#pragma once
// One editable parameter of a scene object, as the property editor, the undo commands
// and the tests share it: the object kind it belongs to, its scene-language keyword
// (the key scene validation reports it under, scene/scene_validation.h), and how to
// read and write it in a SceneDesc. Numbers travel as doubles (a choice as the index
// into its choices, a flag as 0 or 1); texts and vectors as the text of their field.
#include <functional>
#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace tomato::studio {

enum class ObjectKind { Scene, Cloth, Fluid, Emitter, Obstacle, Camera, Light, Output };

// An object of a scene: its kind and its index in the scene's list of that kind (0 for
// the scene, the camera and the output). Emitters are numbered across the fluids, in
// order: the first fluid's, then the second's (emitterAt).
struct ObjectRef {
    ObjectKind kind = ObjectKind::Scene;
    int index = 0;
    bool operator==(const ObjectRef&) const = default;
};

struct PropertySpec {
    enum class Type { Real, Integer, Choice, Flag, Text, Vector };
    std::string key;    // the scene keyword validation reports it under ("mass", "dt")
    std::string label;  // what the editor shows ("mass (kg)")
    Type type = Type::Real;
    std::vector<std::string> choices;  // Choice: the keywords, in enum order
    // Real, Integer, Choice, Flag.
    std::function<double(const SceneDesc&, int index)> get;
    std::function<void(SceneDesc&, int index, double value)> set;
    // Text, Vector: the field's text, and its reading into the scene; set_text returns
    // what is wrong with the text ("" when it was taken).
    std::function<std::string(const SceneDesc&, int index)> get_text;
    std::function<std::string(SceneDesc&, int index, const std::string& text)> set_text;
    // Whether the property applies to the object as it is (a box's min, not a plane's
    // normal); unset: always.
    std::function<bool(const SceneDesc&, int index)> applies;

    bool isText() const { return type == Type::Text || type == Type::Vector; }
    bool appliesTo(const SceneDesc& s, int i) const { return !applies || applies(s, i); }
};

// Builders of the tables (ui/*_properties.cpp). `field` gives the value in a scene.
namespace spec {
template <class T>
using Field = std::function<T&(SceneDesc&, int)>;
PropertySpec real(std::string key, std::string label, Field<Real> field);
PropertySpec integer(std::string key, std::string label, Field<int> field);
PropertySpec flag(std::string key, std::string label, Field<bool> field);
PropertySpec vector(std::string key, std::string label, Field<Vec3> field);
PropertySpec text(std::string key, std::string label, Field<std::string> field);
// A choice among the values of an enum E, numbered 0..n-1 in the order of `names`.
template <class E>
PropertySpec choice(std::string key, std::string label, std::vector<std::string> names,
                    Field<E> field) {
    PropertySpec p;
    p.key = std::move(key);
    p.label = std::move(label);
    p.type = PropertySpec::Type::Choice;
    p.choices = std::move(names);
    p.get = [field](const SceneDesc& s, int i) {
        return double(static_cast<int>(field(const_cast<SceneDesc&>(s), i)));
    };
    p.set = [field](SceneDesc& s, int i, double v) { field(s, i) = static_cast<E>(int(v)); };
    return p;
}
// The same property, shown only when `when` holds.
PropertySpec when(PropertySpec p, std::function<bool(const SceneDesc&, int)> when);
}  // namespace spec

// "x y z" from a field's text; false when it is not three numbers.
bool parseVector(const std::string& text, Vec3& out);
std::string formatVector(const Vec3& v);

}  // namespace tomato::studio
