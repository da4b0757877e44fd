#include "scene/contact_stage.h"

#include <algorithm>

#include "scene/surface_maps.h"

namespace tomato {

ContactStage::ContactStage(spatial::HierarchicalHash& hash, const std::vector<Obstacle>& obstacles,
                           const std::vector<Index>& obstacle_first,
                           const std::vector<ClothDesc>& cloths,
                           const std::vector<ClothObject>& cloth_objects,
                           const std::vector<FluidDesc>& fluids, StageTimes& stages)
    : hash_(hash), stages_(stages) {
    // Sec. 6.4: the membranes are thickened for the particles, which are put back half
    // a particle spacing from the triangle they hit. Flush on the triangle, the layer that
    // landed would be packed into the cloth's plane by the pressure above it, with no
    // fluid below to hold it (the liquid piling up at membranes that the thesis notes), and
    // the solver's density error runs away.
    for (const FluidDesc& f : fluids)
        offsets_.push_back(f.emitters.empty() ? 0 : 0.5 * f.emitters.front().settings.spacing);
    broad_slot_ = stages_.slot("broad_phase");
    contact_slot_ = stages_.slot("contact");
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const Obstacle& o = obstacles[k];
        if (o.triangles.empty() || obstacle_first[k] < 0) continue;
        contact::Membrane m;
        m.x_start = m.x_end = &o.vertices;
        m.triangles = &o.triangles;
        m.static_friction = o.static_friction;
        m.dynamic_friction = o.dynamic_friction;
        m.first_triangle = obstacle_first[k];
        if (o.map) {
            obstacle_surfaces_.push_back(std::make_unique<contact::MappedSurface>(
                o.map, contact::fileTexCoords(o.corner_uvs)));
            m.surface = obstacle_surfaces_.back().get();
        }
        static_membranes_.push_back(m);
    }
    for (const ClothDesc& c : cloths) {
        cloth_static_friction_.push_back(c.static_friction);
        cloth_dynamic_friction_.push_back(c.dynamic_friction);
    }
    // The membranes in the fluids' pressure: each cloth sampled at each fluid's spacing,
    // unless its description opts out (ClothDesc::fluid_samples).
    samples_.resize(fluids.size());
    sample_spacing_.assign(fluids.size(), 0);
    for (std::size_t f = 0; f < fluids.size(); ++f) {
        samples_[f].resize(cloths.size());
        if (fluids[f].emitters.empty()) continue;
        const Real spacing = fluids[f].emitters.front().settings.spacing;
        sample_spacing_[f] = spacing;
        for (std::size_t k = 0; k < cloths.size() && k < cloth_objects.size(); ++k)
            if (cloths[k].fluid_samples)
                samples_[f][k] = MembraneSamples(cloth_objects[k].cloth().positions(),
                                                 cloth_objects[k].cloth().triangles(), spacing);
    }
    rest_x_.resize(fluids.size());
    rest_psi_.resize(fluids.size());
    for (std::size_t f = 0; f < fluids.size(); ++f)
        for (std::size_t k = 0; k < cloths.size() && k < cloth_objects.size(); ++k)
            samples_[f][k].appendPositions(cloth_objects[k].cloth().positions(), rest_x_[f]);
    impulses_.resize(cloths.size());
    pending_.resize(cloths.size());
    saved_forces_.resize(cloths.size());
    applied_.assign(cloths.size(), 0);
}

void ContactStage::setClothMaps(const std::vector<std::shared_ptr<const contact::SurfaceMap>>& maps,
                                const std::vector<ClothObject>& cloths) {
    cloth_surfaces_.clear();
    cloth_surfaces_.resize(cloths.size());
    for (std::size_t k = 0; k < cloths.size() && k < maps.size(); ++k)
        if (maps[k])
            cloth_surfaces_[k] = std::make_unique<contact::MappedSurface>(
                tomato::clothSurface(maps[k], cloths[k].cloth().mesh()));
    // A mapped cloth's samples are laid out again without its holes (membrane_samples.h).
    for (std::size_t f = 0; f < samples_.size(); ++f) {
        bool changed = false;
        for (std::size_t k = 0; k < samples_[f].size() && k < cloths.size(); ++k)
            if (cloth_surfaces_[k] && samples_[f][k].size() > 0) {
                samples_[f][k] =
                    MembraneSamples(cloths[k].cloth().positions(), cloths[k].cloth().triangles(),
                                    sample_spacing_[f], cloth_surfaces_[k].get());
                changed = true;
            }
        if (!changed) continue;
        rest_x_[f].clear();
        rest_psi_[f].clear();
        for (std::size_t k = 0; k < samples_[f].size() && k < cloths.size(); ++k)
            samples_[f][k].appendPositions(cloths[k].cloth().positions(), rest_x_[f]);
    }
}

void ContactStage::applyImpulses(std::vector<ClothObject>& cloths, Real h) {
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        Vec3Array& imp = impulses_[k];
        applied_[k] = 0;
        bool any = false;
        for (const Vec3& i : imp) any |= i.squaredNorm() > 0;
        if (!any) continue;
        Vec3Array& f = cloths[k].cloth().externalForces();
        saved_forces_[k] = f;
        for (std::size_t i = 0; i < f.size(); ++i) f[i] += imp[i] / h;
        applied_[k] = 1;
    }
}

void ContactStage::placeSamples(const std::vector<ClothObject>& cloths,
                                const std::vector<fluid::Fluid*>& fluids, Real h) {
    ScopedStage stage(stages_, contact_slot_);
    for (std::size_t f = 0; f < fluids.size() && f < samples_.size(); ++f) {
        if (sampleCount(f) == 0) continue;
        if (rest_psi_[f].size() != rest_x_[f].size())
            rest_psi_[f] = fluids[f]->boundaryPsiAt(rest_x_[f]);
        sample_x_.clear(), sample_v_.clear(), sample_psi_.clear();
        std::size_t first = 0;
        for (std::size_t k = 0; k < cloths.size(); ++k) {
            const MembraneSamples& m = samples_[f][k];
            if (m.size() == 0) continue;
            const Vec3Array &x0 = cloths[k].startPositions(), &x1 = cloths[k].cloth().positions();
            m.appendPositions(x0, sample_x_);
            m.appendVelocities(x0, x1, h, sample_v_);
            m.appendPsi(x0, rest_psi_[f], first, sample_psi_);
            first += std::size_t(m.size());
        }
        fluids[f]->setMovingSamples(sample_x_, sample_v_, sample_psi_);
    }
}

void ContactStage::saveCheckpoint(BinaryWriter& out) const {
    out.u64(impulses_.size());
    for (const Vec3Array& imp : impulses_) out.vec3s(imp);
    out.vec3(impulse_sum_), out.real(impulse_seconds_), out.vec3(pressure_sum_);
    for (const Vec3Array& p : pending_) out.vec3s(p);
    out.i64(frame_contacts_), out.i64(frame_leaks_), out.i64(total_contacts_),
        out.i64(total_leaks_);
}

void ContactStage::loadCheckpoint(BinaryReader& in) {
    if (in.u64() != impulses_.size()) throw corruptData("the contact stage's cloths differ");
    for (Vec3Array& imp : impulses_) imp = in.vec3s();
    impulse_sum_ = in.vec3(), impulse_seconds_ = in.real(), pressure_sum_ = in.vec3();
    for (Vec3Array& p : pending_) p = in.vec3s();
    frame_contacts_ = in.i64(), frame_leaks_ = in.i64();
    total_contacts_ = in.i64(), total_leaks_ = in.i64();
}

void ContactStage::restoreForces(std::vector<ClothObject>& cloths) {
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        if (!applied_[k]) continue;
        cloths[k].cloth().externalForces() = saved_forces_[k];
        applied_[k] = 0;
    }
}

void ContactStage::run(std::vector<ClothObject>& cloths, const std::vector<fluid::Fluid*>& fluids,
                       Real h) {
    std::vector<contact::Membrane> membranes = static_membranes_;
    {
        ScopedStage stage(stages_, broad_slot_);
        hash_.beginStep();
        for (std::size_t k = 0; k < cloths.size(); ++k) {
            const cloth::Cloth& c = cloths[k].cloth();
            contact::Membrane m;
            m.x_start = &cloths[k].startPositions();
            m.x_end = &c.positions();
            m.triangles = &c.triangles();
            m.inverse_masses = &c.forceModel().inverseMasses();
            m.static_friction = cloth_static_friction_[k];
            m.dynamic_friction = cloth_dynamic_friction_[k];
            m.first_triangle =
                hash_.triangles().add(*m.x_start, *m.x_end, c.triangles(), hash_.epsilon());
            impulses_[k].assign(c.positions().size(), Vec3::Zero());
            m.impulses = &impulses_[k];
            m.surface = clothSurface(k);
            membranes.push_back(m);
        }
        hash_.insertTriangles();
    }
    solver_.setMembranes(membranes);
    for (std::size_t k = 0; k < fluids.size(); ++k) {
        fluid::Fluid* f = fluids[k];
        {
            ScopedStage stage(stages_, broad_slot_);
            pairs_.clear();
            hash_.collectParticleCandidates(f->startPositions(), f->positions(), pairs_);
        }
        ScopedStage stage(stages_, contact_slot_);
        contact::ParticlePaths p;
        p.x_start = &f->startPositions();
        p.x_end = &f->predictedPositions();
        p.v = &f->predictedVelocities();
        p.mass = f->particleMass();
        if (k < offsets_.size() && offsets_[k] > 0) p.offset = offsets_[k];
        const long long hits = solver_.resolve(p, pairs_, h);
        const long long leaks = leaks_.count(f->startPositions(), f->positions(), membranes);
        frame_contacts_ += hits, total_contacts_ += hits;
        frame_leaks_ += leaks, total_leaks_ += leaks;
    }
    // The pressure the fluids put on the membrane samples, by weight to the vertices,
    // into each cloth's pending pressure impulse, of which the share h / tau goes on
    // with this step's impulses (a first-order low-pass of the force, time constant
    // kPressureSeconds): every impulse is passed on in full over the following steps, so
    // momentum is kept and a steady load arrives unchanged; but the particle-scale
    // spikes of the incompressible solve no longer kick the light vertices one by one.
    // Unfiltered, water resting in a 0.1 kg sheet pinned at its corners (the contact
    // tests' pool) throws itself out within 0.25 s; tau = 0.005 s does too, 0.01 s
    // barely holds, 0.02-0.04 s settle (0.04 m/s after 2 s), 0.1 s lags the cloth
    // enough to pump the sloshing again.
    bool pressure = false;
    for (std::size_t f = 0; f < fluids.size() && f < samples_.size(); ++f) {
        if (fluids[f]->movingSampleCount() != sampleCount(f) || sampleCount(f) == 0) continue;
        const Vec3Array& j = fluids[f]->movingSampleImpulses();
        Index first = 0;
        for (std::size_t k = 0; k < cloths.size(); ++k) {
            const MembraneSamples& m = samples_[f][k];
            if (m.size() == 0) continue;
            pending_[k].resize(impulses_[k].size(), Vec3::Zero());
            m.spreadImpulses(j, first, pending_[k]);
            first += m.size();
        }
        pressure = true;
    }
    if (pressure) {
        const Real share = std::min<Real>(1, h / kPressureSeconds);
        for (std::size_t k = 0; k < cloths.size(); ++k)
            for (std::size_t i = 0; i < pending_[k].size(); ++i) {
                const Vec3 passed = share * pending_[k][i];
                impulses_[k][i] += passed;
                pending_[k][i] -= passed;
                pressure_sum_ += passed;
            }
    }
    for (const Vec3Array& imp : impulses_)
        for (const Vec3& i : imp) impulse_sum_ += i;
    impulse_seconds_ += h;
}

}  // namespace tomato
