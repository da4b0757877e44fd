// The cloth's parameters (thesis ch. 4 and 9.2): shape, material, damping, pins,
// integrator, velocity filter, linear solver and the reaction to instability.
#include <sstream>

#include "property_tables.h"

namespace tomato::studio {

namespace {

template <class E>
std::vector<std::string> names(std::initializer_list<E> values) {
    std::vector<std::string> out;
    for (E v : values) out.emplace_back(cloth::toString(v));
    return out;
}

// The `pin` statement as its field shows it: "none", "corners" or vertex indices.
PropertySpec pins() {
    PropertySpec p;
    p.key = "pin";
    p.label = "pins";
    p.type = PropertySpec::Type::Text;
    p.get_text = [](const SceneDesc& s, int i) -> std::string {
        const ClothDesc& c = s.cloths[i];
        if (c.pin_mode == PinMode::None) return "none";
        if (c.pin_mode == PinMode::Corners) return "corners";
        std::string out;
        for (int v : c.pins) {
            if (!out.empty()) out += ' ';
            out += std::to_string(v);
        }
        return out;
    };
    p.set_text = [](SceneDesc& s, int i, const std::string& text) -> std::string {
        ClothDesc& c = s.cloths[i];
        std::istringstream in(text);
        std::string word;
        std::vector<int> list;
        while (in >> word) {
            if (word == "none" || word == "corners") {
                if (!list.empty() || (in >> word)) return "none or corners stand alone";
                c.pin_mode = word == "none" ? PinMode::None : PinMode::Corners;
                c.pins.clear();
                return "";
            }
            std::size_t used = 0;
            int v = 0;
            try {
                v = std::stoi(word, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != word.size()) return "'" + word + "' is not a vertex index";
            list.push_back(v);
        }
        c.pin_mode = list.empty() ? PinMode::None : PinMode::Indices;
        c.pins = list;
        return "";
    };
    return p;
}

}  // namespace

std::vector<PropertySpec> clothProperties() {
    using namespace spec;
    using cloth::DampingModel;
    using cloth::IntegratorKind;
    auto grid = [](const SceneDesc& s, int i) { return s.cloths[i].shape == ClothShape::Grid; };
    auto mesh = [](const SceneDesc& s, int i) { return s.cloths[i].shape == ClothShape::Mesh; };
    auto c = [](SceneDesc& s, int i) -> ClothDesc& { return s.cloths[i]; };
    auto m = [](SceneDesc& s, int i) -> cloth::Material& { return s.cloths[i].material; };
    auto in = [](SceneDesc& s, int i) -> cloth::IntegratorSettings& {
        return s.cloths[i].integrator;
    };
    std::vector<PropertySpec> v;
    v.push_back(when(
        integer("grid", "grid nx", [=](SceneDesc& s, int i) -> int& { return c(s, i).grid_nx; }),
        grid));
    v.push_back(when(
        integer("grid", "grid ny", [=](SceneDesc& s, int i) -> int& { return c(s, i).grid_ny; }),
        grid));
    v.push_back(when(
        real("size", "size x (m)", [=](SceneDesc& s, int i) -> Real& { return c(s, i).size_x; }),
        grid));
    v.push_back(when(
        real("size", "size y (m)", [=](SceneDesc& s, int i) -> Real& { return c(s, i).size_y; }),
        grid));
    v.push_back(when(vector("center", "center (m)",
                            [=](SceneDesc& s, int i) -> Vec3& { return c(s, i).center; }),
                     grid));
    v.push_back(when(text("mesh", "mesh file",
                          [=](SceneDesc& s, int i) -> std::string& { return c(s, i).mesh; }),
                     mesh));
    v.push_back(when(
        real("scale", "scale", [=](SceneDesc& s, int i) -> Real& { return c(s, i).scale; }), mesh));
    v.push_back(when(vector("translate", "translate (m)",
                            [=](SceneDesc& s, int i) -> Vec3& { return c(s, i).translate; }),
                     mesh));
    v.push_back(text("texture", "texture (PNG)",
                     [=](SceneDesc& s, int i) -> std::string& { return c(s, i).texture; }));
    v.push_back(text("maps", "maps (composite PNG)",
                     [=](SceneDesc& s, int i) -> std::string& { return c(s, i).maps.file; }));
    v.push_back(real("maps", "map height at red 255 (m)",
                     [=](SceneDesc& s, int i) -> Real& { return c(s, i).maps.height; }));
    v.push_back(
        real("mass", "mass (kg)", [=](SceneDesc& s, int i) -> Real& { return m(s, i).mass; }));
    v.push_back(real("stretch", "stretch (N/m)",
                     [=](SceneDesc& s, int i) -> Real& { return m(s, i).stretch; }));
    v.push_back(
        real("shear", "shear (N/m)", [=](SceneDesc& s, int i) -> Real& { return m(s, i).shear; }));
    v.push_back(
        real("bend", "bend (N/m)", [=](SceneDesc& s, int i) -> Real& { return m(s, i).bend; }));
    v.push_back(choice<DampingModel>(
        "damping", "damping model",
        names({DampingModel::None, DampingModel::Spring, DampingModel::Point,
               DampingModel::Projected}),
        [=](SceneDesc& s, int i) -> DampingModel& { return m(s, i).damping_model; }));
    v.push_back(real("damping", "damping (N s/m)",
                     [=](SceneDesc& s, int i) -> Real& { return m(s, i).damping; }));
    v.push_back(real("air_friction", "air friction (N s/m)",
                     [=](SceneDesc& s, int i) -> Real& { return m(s, i).air_friction; }));
    v.push_back(
        vector("wind", "wind (m/s)", [=](SceneDesc& s, int i) -> Vec3& { return m(s, i).wind; }));
    v.push_back(real("friction", "static friction",
                     [=](SceneDesc& s, int i) -> Real& { return c(s, i).static_friction; }));
    v.push_back(real("friction", "dynamic friction",
                     [=](SceneDesc& s, int i) -> Real& { return c(s, i).dynamic_friction; }));
    v.push_back(pins());
    v.push_back(choice<IntegratorKind>(
        "integrator", "integrator",
        names({IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler,
               IntegratorKind::Verlet, IntegratorKind::RK4, IntegratorKind::BackwardEuler,
               IntegratorKind::BDF2}),
        [=](SceneDesc& s, int i) -> IntegratorKind& { return in(s, i).kind; }));
    v.push_back(real("dt", "dt (s)", [=](SceneDesc& s, int i) -> Real& { return in(s, i).dt; }));
    v.push_back(real("filter", "filter lambda",
                     [=](SceneDesc& s, int i) -> Real& { return in(s, i).filter; }));
    v.push_back(choice<cloth::FilterForm>(
        "filter", "filter form", names({cloth::FilterForm::Consistent, cloth::FilterForm::Thesis}),
        [=](SceneDesc& s, int i) -> cloth::FilterForm& { return in(s, i).filter_form; }));
    using cloth::LinearSolverKind;
    v.push_back(choice<LinearSolverKind>(
        "solver", "linear solver",
        names({LinearSolverKind::CG, LinearSolverKind::Cholmod, LinearSolverKind::Multigrid}),
        [=](SceneDesc& s, int i) -> LinearSolverKind& { return in(s, i).solver; }));
    v.push_back(real("tol", "solver tolerance",
                     [=](SceneDesc& s, int i) -> Real& { return in(s, i).cg_tolerance; }));
    v.push_back(integer("max_iter", "solver max iterations",
                        [=](SceneDesc& s, int i) -> int& { return in(s, i).cg_max_iterations; }));
    using cloth::OnInstability;
    v.push_back(choice<OnInstability>(
        "on_instability", "on instability",
        names({OnInstability::Stop, OnInstability::HalveDt, OnInstability::Implicit}),
        [=](SceneDesc& s, int i) -> OnInstability& { return in(s, i).on_instability; }));
    return v;
}

}  // namespace tomato::studio
