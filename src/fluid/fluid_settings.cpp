#include "fluid/fluid_settings.h"

#include <cmath>
#include <iterator>
#include <sstream>

// Solver names and the one validation of a fluid's settings (fluid_settings.h): kept
// apart from the solvers, so the scene parser and its fuzzer need none of them.
namespace tomato::fluid {

namespace {
constexpr SolverKind kSolvers[] = {SolverKind::SPH, SolverKind::Clavet, SolverKind::DFSPH};
}  // namespace

const char* solverName(SolverKind kind) {
    switch (kind) {
        case SolverKind::SPH:
            return "sph";
        case SolverKind::Clavet:
            return "clavet";
        case SolverKind::DFSPH:
            return "dfsph";
    }
    return "?";
}

const char* emitterName(EmitterKind kind) {
    switch (kind) {
        case EmitterKind::Block:
            return "block";
        case EmitterKind::Sphere:
            return "sphere";
        case EmitterKind::Nozzle:
            return "nozzle";
    }
    return "?";
}

bool solverByName(const std::string& name, SolverKind& kind) {
    for (SolverKind k : kSolvers)
        if (name == solverName(k)) {
            kind = k;
            return true;
        }
    return false;
}

std::string solverNames() {
    std::string s;
    const std::size_t n = std::size(kSolvers);
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) s += i + 1 == n ? " or " : ", ";
        s += solverName(kSolvers[i]);
    }
    return s;
}

namespace {
std::string num(Real v) {
    std::ostringstream o;
    o << v;
    return o.str();
}
}  // namespace

std::vector<SettingIssue> validateSettings(const FluidSettings& s) {
    std::vector<SettingIssue> out;
    const auto check = [&](bool ok, const char* key, const std::string& message) {
        if (!ok) out.push_back({key, message, -1});
    };
    // Written as !(v > 0) so that NaN fails too.
    const auto positive = [&](const char* key, Real v) {
        check(v > 0, key, std::string(key) + " must be > 0, got " + num(v));
    };
    const auto non_negative = [&](const char* key, Real v) {
        check(v >= 0, key, std::string(key) + " must be >= 0, got " + num(v));
    };
    const auto unit = [&](const char* key, Real v) {
        check(v >= 0 && v <= 1, key, std::string(key) + " must be in [0, 1], got " + num(v));
    };
    bool known = false;
    for (SolverKind k : kSolvers) known = known || k == s.solver;
    check(known, "solver", "unknown solver; use " + solverNames());
    positive("rest_density", s.rest_density);
    positive("stiffness", s.stiffness);
    non_negative("near_stiffness", s.near_stiffness);
    non_negative("viscosity", s.viscosity);
    non_negative("surface_tension", s.surface_tension);
    // Only sph has a surface-tension force: elsewhere the value would be dropped unseen.
    check(!(s.surface_tension > 0) || s.solver == SolverKind::SPH, "surface_tension",
          std::string("surface_tension applies to the sph solver only, this fluid uses ") +
              solverName(s.solver) +
              (s.solver == SolverKind::Clavet ? " (its near pressure gives cohesion)" : "") +
              "; remove it or use solver sph");
    positive("radius", s.radius);
    positive("dt", s.dt);
    unit("cfl", s.cfl);
    positive("min_dt", s.min_dt);
    // Adaptive steps lie in [min_dt, dt]: an empty interval would stop every run.
    if (s.cfl > 0 && s.min_dt > 0 && s.dt > 0)
        check(s.min_dt <= s.dt, "min_dt",
              "min_dt must be <= dt with cfl stepping, got min_dt " + num(s.min_dt) + " and dt " +
                  num(s.dt));
    unit("xsph", s.xsph);
    non_negative("wall_friction", s.wall_friction);
    positive("density_tolerance", s.density_tolerance);
    positive("divergence_tolerance", s.divergence_tolerance);
    non_negative("max_density_tolerance", s.max_density_tolerance);
    check(s.max_iterations >= 1, "max_iterations",
          "max_iterations must be >= 1, got " + std::to_string(s.max_iterations));
    check(s.reorder_interval >= 0, "reorder_interval",
          "reorder_interval must be >= 0 (0 = never), got " + std::to_string(s.reorder_interval));
    check(s.pair_loops.empty() || s.pair_loops == "portable" || s.pair_loops == "avx512",
          "pair_loops",
          "pair loops '" + s.pair_loops +
              "' do not exist; use portable or avx512 (or leave them unset)");
    return out;
}

std::vector<SettingIssue> validateFluid(const FluidSettings& s,
                                        const std::vector<EmitterSettings>& emitters) {
    std::vector<SettingIssue> out = validateSettings(s);
    if (emitters.empty()) {
        out.push_back({"", "needs at least one emitter: block, sphere or nozzle", -1});
        return out;
    }
    const Real spacing = emitters.front().spacing;
    for (std::size_t k = 1; k < emitters.size(); ++k)
        if (emitters[k].spacing != spacing)
            out.push_back({"spacing",
                           "all emitters must use the same spacing (got " + num(spacing) + " and " +
                               num(emitters[k].spacing) + ")",
                           int(k)});
    // The kernels need enough neighbours inside h, and the neighbour search's cost grows
    // with (h / spacing)^3. A spacing <= 0 is the emitter's own error.
    if (spacing > 0 && s.radius > 0 && !(s.radius >= 1.5 * spacing && s.radius <= 6 * spacing))
        out.push_back({"radius",
                       "radius " + num(s.radius) +
                           " m should be 1.5 to 6 times the particle spacing " + num(spacing) +
                           " m (2 is usual)",
                       -1});
    return out;
}

}  // namespace tomato::fluid
