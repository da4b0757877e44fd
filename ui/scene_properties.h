#pragma once
// The editable parameters of a scene's objects, as a table the property editor, the undo
// commands and the tests share: each names its object, its scene-language keyword (the
// key validation reports it under, scene/scene_validation.h), how to read and write it
// in a SceneDesc. Values travel as doubles; a choice is the index into its choices.
#include <functional>
#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace tomato::studio {

enum class ObjectKind { Scene, Cloth, Fluid, Obstacle, Camera, Light, Output };

struct ObjectRef {
    ObjectKind kind = ObjectKind::Scene;
    int index = 0;  // into the scene's list of that kind (0 for scene, camera, output)
    bool operator==(const ObjectRef&) const = default;
};

struct PropertySpec {
    enum class Type { Real, Integer, Choice };
    std::string key;    // the scene keyword validation reports it under ("mass", "dt")
    std::string label;  // what the editor shows ("mass (kg)")
    Type type = Type::Real;
    std::vector<std::string> choices;  // Choice: the keywords, in enum order
    std::function<double(const SceneDesc&, int index)> get;
    std::function<void(SceneDesc&, int index, double value)> set;
};

// The editable properties of an object of that kind (empty for kinds with none yet).
const std::vector<PropertySpec>& propertiesOf(ObjectKind kind);
// The property of `kind` written `label`; null when there is none.
const PropertySpec* findProperty(ObjectKind kind, const std::string& label);

// Whether `ref` names an object of `scene`.
bool exists(const SceneDesc& scene, const ObjectRef& ref);
// What the tree shows for it: `cloth "hanky"`, `camera`.
std::string displayName(const SceneDesc& scene, const ObjectRef& ref);

// What the scene validation says about `scene`, sorted for the editor: the messages
// about property `key` of object `ref` (empty key: about the object as a whole).
struct FieldFindings {
    std::vector<std::pair<std::string, std::string>> by_key;  // (key, message)
    std::vector<std::string> other;                           // elsewhere in the scene
};
FieldFindings validateForEditor(const SceneDesc& scene, const ObjectRef& ref);

}  // namespace tomato::studio
