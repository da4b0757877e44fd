#include "scene/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "scene/cloth_builder.h"
#include "scene/fluid_builder.h"

namespace tomato {

namespace {

std::string fmt(Real v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
}

// Below this a halved dt no longer makes progress worth having; the run stops.
constexpr Real kSmallestDt = 1e-9;

}  // namespace

World::World(const SceneDesc& scene) : scene_(scene), frame_dt_(1.0 / scene.fps) {
    cloths_.reserve(scene.cloths.size());
    for (const ClothDesc& d : scene.cloths)
        cloths_.push_back({d.name, buildCloth(scene, d), d.integrator.on_instability, d.integrator.dt});
    for (const FluidDesc& d : scene.fluids) fluids_.push_back({d.name, buildFluid(scene, d)});
    // Only stages this scene has are created, so report.json lists only those.
    if (!cloths_.empty()) cloth_stage_ = stages_.slot("cloth");
    if (!fluids_.empty()) fluid_stage_ = stages_.slot("fluid");
}

long long World::steps() const {
    long long n = 0;
    for (const auto& c : cloths_) n = std::max(n, c.steps);
    for (const auto& f : fluids_) n = std::max(n, f.steps);
    return n;
}

void World::advanceCloth(ClothObject& c, Real t_end, FrameRecord& record) {
    const Vec3& g = scene_.gravity;
    bool first = true;  // the frame's error estimate is taken on its first step
    while (t_end - c.time > 1e-12 * std::max<Real>(1, t_end)) {
        // A whole number of equal steps to the frame end, none longer than dt.
        const Real remaining = t_end - c.time;
        const Real n = std::ceil(remaining / c.dt - 1e-9);
        const Real h = remaining / std::max<Real>(1, n);
        if (first) {
            record.error_estimate = std::max(record.error_estimate, c.cloth.errorEstimate(h, g));
            first = false;
        }
        if (c.cloth.step(h, g)) {
            c.time += h;
            ++c.steps;
            continue;
        }
        // The step failed and the cloth restored its state: apply the scene's policy.
        const Real predicted = c.cloth.predictedMaxDt();
        const std::string where = "cloth \"" + c.name + "\" went unstable at step " +
                                  std::to_string(c.steps + 1) + " (t = " + fmt(c.time) +
                                  " s) with " + std::string(cloth::toString(c.cloth.settings().kind)) +
                                  ", dt = " + fmt(h) + " s against a predicted largest stable dt of " +
                                  fmt(predicted) + " s";
        switch (c.on_instability) {
            case cloth::OnInstability::Stop:
                throw InstabilityError(where + "; lower dt, add a velocity filter, or set `on_instability implicit`");
            case cloth::OnInstability::HalveDt:
                if (h / 2 < kSmallestDt) throw InstabilityError(where + "; halving dt did not help (dt < 1e-9 s)");
                c.dt = h / 2;
                events_.push_back(where + "; dt halved to " + fmt(c.dt) + " s");
                break;
            case cloth::OnInstability::Implicit: {
                if (cloth::isImplicit(c.cloth.settings().kind))
                    throw InstabilityError(where + "; the implicit integrator could not recover");
                cloth::IntegratorSettings s = c.cloth.settings();
                s.kind = cloth::IntegratorKind::BackwardEuler;
                s.filter = 0;
                c.cloth.setSettings(s);
                events_.push_back(where + "; switched to backward_euler");
                break;
            }
        }
    }
    c.time = t_end;
}

FrameRecord World::advanceFrame() {
    FrameRecord record;
    record.index = frame_ + 1;
    const Real t_end = (frame_ + 1) * frame_dt_;
    Stopwatch wall;
    const Vec3& g = scene_.gravity;
    if (!cloths_.empty()) {
        ScopedStage stage(stages_, cloth_stage_);
        for (ClothObject& c : cloths_) advanceCloth(c, t_end, record);
    }
    if (!fluids_.empty()) {
        ScopedStage stage(stages_, fluid_stage_);
        for (FluidObject& f : fluids_) {
            fluid::FrameStats st;
            try {
                st = f.fluid->advance(frame_dt_, g, t_end - frame_dt_);
            } catch (const InstabilityError& e) {
                throw InstabilityError("fluid \"" + f.name + "\" went unstable in frame " +
                                       std::to_string(record.index) + ": " + e.what());
            }
            f.steps += st.steps;
            record.fluids.push_back({f.name, int(st.particles), st.steps, st.dt_min, st.dt_max,
                                     st.max_density_error, st.mean_density_error});
        }
    }
    for (const FluidObject& f : fluids_) {
        record.kinetic_energy += f.fluid->kineticEnergy();
        record.potential_energy += f.fluid->potentialEnergy(g);
    }
    for (const ClothObject& c : cloths_) {
        record.kinetic_energy += c.cloth.kineticEnergy();
        record.potential_energy += c.cloth.potentialEnergy(g);
        record.max_strain = std::max(record.max_strain, c.cloth.maxStrain());
    }
    ++frame_;
    record.time = t_end;
    record.wall_seconds = wall.seconds();
    return record;
}

}  // namespace tomato
