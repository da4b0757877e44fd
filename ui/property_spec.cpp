#include "property_spec.h"

#include <sstream>

#include "scene/scene_writer.h"

namespace tomato::studio {

namespace spec {

namespace {
PropertySpec named(std::string key, std::string label, PropertySpec::Type type) {
    PropertySpec p;
    p.key = std::move(key);
    p.label = std::move(label);
    p.type = type;
    return p;
}
// Reads go through the same accessor as writes; they never change the scene.
template <class T>
T& read(const Field<T>& field, const SceneDesc& s, int i) {
    return field(const_cast<SceneDesc&>(s), i);
}
}  // namespace

PropertySpec real(std::string key, std::string label, Field<Real> field) {
    PropertySpec p = named(std::move(key), std::move(label), PropertySpec::Type::Real);
    p.get = [field](const SceneDesc& s, int i) { return double(read(field, s, i)); };
    p.set = [field](SceneDesc& s, int i, double v) { field(s, i) = v; };
    return p;
}

PropertySpec integer(std::string key, std::string label, Field<int> field) {
    PropertySpec p = named(std::move(key), std::move(label), PropertySpec::Type::Integer);
    p.get = [field](const SceneDesc& s, int i) { return double(read(field, s, i)); };
    p.set = [field](SceneDesc& s, int i, double v) { field(s, i) = static_cast<int>(v); };
    return p;
}

PropertySpec flag(std::string key, std::string label, Field<bool> field) {
    PropertySpec p = named(std::move(key), std::move(label), PropertySpec::Type::Flag);
    p.get = [field](const SceneDesc& s, int i) { return read(field, s, i) ? 1.0 : 0.0; };
    p.set = [field](SceneDesc& s, int i, double v) { field(s, i) = v != 0; };
    return p;
}

PropertySpec vector(std::string key, std::string label, Field<Vec3> field) {
    PropertySpec p = named(std::move(key), std::move(label), PropertySpec::Type::Vector);
    p.get_text = [field](const SceneDesc& s, int i) { return formatVector(read(field, s, i)); };
    p.set_text = [field](SceneDesc& s, int i, const std::string& t) -> std::string {
        Vec3 v;
        if (!parseVector(t, v)) return "not three numbers (x y z)";
        field(s, i) = v;
        return "";
    };
    return p;
}

PropertySpec text(std::string key, std::string label, Field<std::string> field) {
    PropertySpec p = named(std::move(key), std::move(label), PropertySpec::Type::Text);
    p.get_text = [field](const SceneDesc& s, int i) { return read(field, s, i); };
    p.set_text = [field](SceneDesc& s, int i, const std::string& t) -> std::string {
        field(s, i) = t;
        return "";
    };
    return p;
}

PropertySpec when(PropertySpec p, std::function<bool(const SceneDesc&, int)> when) {
    p.applies = std::move(when);
    return p;
}

}  // namespace spec

bool parseVector(const std::string& text, Vec3& out) {
    std::istringstream in(text);
    double x = 0, y = 0, z = 0;
    std::string rest;
    if (!(in >> x >> y >> z) || (in >> rest)) return false;
    out = Vec3(x, y, z);
    return true;
}

std::string formatVector(const Vec3& v) {
    return formatReal(v.x()) + " " + formatReal(v.y()) + " " + formatReal(v.z());
}

}  // namespace tomato::studio
