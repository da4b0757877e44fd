#include <algorithm>
#include <cmath>
#include <ostream>

#include "app/commands.h"
#include "app/stability_report.h"
#include "cloth/stability.h"
#include "core/error.h"
#include "scene/cloth_builder.h"
#include "scene/scene_parser.h"

namespace tomato::app {

namespace {
nlohmann::json num(Real v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json stabilityReport(const SceneDesc& scene, const ClothDesc& desc, const StabilityOptions& opt) {
    cloth::Cloth c = buildCloth(scene, desc);
    const Real k0 = c.k0();
    nlohmann::json j;
    j["cloth"] = desc.name;
    j["k0"] = k0;
    // Boxerman's criterion (eq. 4.6) with the mean damping per unit mass of the cloth.
    const Real mean_mass = desc.material.mass / Real(c.vertexCount());
    j["boxerman_dt_max"] = num(cloth::boxermanMaxDt(k0, desc.material.damping / mean_mass));
    j["results"] = nlohmann::json::array();

    std::vector<Real> lambdas = opt.lambdas;
    if (desc.integrator.filter > 0 &&
        std::find(lambdas.begin(), lambdas.end(), desc.integrator.filter) == lambdas.end())
        lambdas.push_back(desc.integrator.filter);

    using cloth::IntegratorKind;
    const cloth::ClothMesh mesh = buildClothMesh(scene, desc);
    const std::vector<Index> pins = pinnedVertices(desc, Index(mesh.rest.size()));
    for (IntegratorKind kind : {IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler,
                                IntegratorKind::Verlet, IntegratorKind::RK4})
        for (Real lambda : lambdas) {
            const Real k = lambda > 0 ? cloth::largestEigenvalue(c.forceModel(), c.positions(), lambda) : k0;
            cloth::IntegratorSettings s = desc.integrator;
            s.kind = kind;
            s.filter = lambda;
            cloth::EmpiricalOptions eo;
            eo.steps = opt.steps;
            const Real empirical = cloth::empiricalMaxDt(mesh, desc.material, pins, s, eo);
            j["results"].push_back({{"integrator", std::string(cloth::toString(kind))},
                                    {"lambda", lambda},
                                    {"k0", k},
                                    {"predicted_dt_max", num(cloth::predictedMaxDt(kind, k))},
                                    {"empirical_dt_max", num(empirical)}});
        }
    return j;
}

int stabilityCommand(const StabilityOptions& opt, std::ostream& out, std::ostream& err) {
    SceneDesc scene;
    try {
        scene = parseSceneFile(opt.scene);
        if (scene.cloths.empty()) throw InputError(opt.scene + ": the scene has no cloth to analyse");
        const ClothDesc* desc = &scene.cloths.front();
        if (!opt.cloth.empty()) {
            auto it = std::find_if(scene.cloths.begin(), scene.cloths.end(),
                                   [&](const ClothDesc& c) { return c.name == opt.cloth; });
            if (it == scene.cloths.end()) throw InputError(opt.scene + ": no cloth named \"" + opt.cloth + "\"");
            desc = &*it;
        }
        for (Real l : opt.lambdas)
            if (!(l >= 0)) throw InputError("--lambda must be >= 0, got " + std::to_string(l));
        out << stabilityReport(scene, *desc, opt).dump(2) << '\n';
        return kOk;
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
}

}  // namespace tomato::app
