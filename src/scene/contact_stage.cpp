#include "scene/contact_stage.h"

#include "scene/surface_maps.h"

namespace tomato {

ContactStage::ContactStage(spatial::HierarchicalHash& hash, const std::vector<Obstacle>& obstacles,
                           const std::vector<Index>& obstacle_first,
                           const std::vector<ClothDesc>& cloths,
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
    impulses_.resize(cloths.size());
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

void ContactStage::saveCheckpoint(BinaryWriter& out) const {
    out.u64(impulses_.size());
    for (const Vec3Array& imp : impulses_) out.vec3s(imp);
    out.vec3(impulse_sum_), out.real(impulse_seconds_);
    out.i64(frame_contacts_), out.i64(frame_leaks_), out.i64(total_contacts_),
        out.i64(total_leaks_);
}

void ContactStage::loadCheckpoint(BinaryReader& in) {
    if (in.u64() != impulses_.size()) throw corruptData("the contact stage's cloths differ");
    for (Vec3Array& imp : impulses_) imp = in.vec3s();
    impulse_sum_ = in.vec3(), impulse_seconds_ = in.real();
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
    for (const Vec3Array& imp : impulses_)
        for (const Vec3& i : imp) impulse_sum_ += i;
    impulse_seconds_ += h;
}

}  // namespace tomato
