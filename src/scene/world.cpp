#include "scene/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "scene/cloth_builder.h"
#include "scene/fluid_builder.h"
#include "scene/surface_maps.h"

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
    obstacles_ = buildObstacles(scene_);
    // The hash serves the fluids' neighbour lists and, with the contact stage, the broad
    // phase of whatever collides: a scene without a fluid builds none.
    std::vector<Index> obstacle_first(obstacles_.size(), -1);
    bool has_triangles = !scene_.cloths.empty();
    // Cloth contact meets mesh obstacles through the hash too (boxes, planes and spheres
    // analytically): their triangles' boxes are grown by the thickest cloth, so that a
    // vertex ending within its thickness of a triangle finds it.
    Real cloth_reach = 0;
    for (const ClothDesc& d : scene_.cloths) cloth_reach = std::max(cloth_reach, d.thickness);
    bool cloth_meshes = false;
    for (const Obstacle& o : obstacles_)
        cloth_meshes |= !scene_.cloths.empty() && o.shape == ObstacleShape::Mesh;
    if (!scene_.fluids.empty() || cloth_meshes) {
        hash_ = std::make_unique<spatial::HierarchicalHash>();
        for (std::size_t k = 0; k < obstacles_.size(); ++k) {
            const Obstacle& o = obstacles_[k];
            // Boxes (and planes, which have no triangles) bound the fluid analytically,
            // with a position clamp that nothing crosses (fluid/walls.h): colliding with
            // their triangles too would cost a dam break a fifth of its fluid time for no
            // contact. Meshes and spheres are sampled boundaries: the CCD is their guarantee.
            if (o.triangles.empty() || o.shape == ObstacleShape::Box) continue;
            if (scene_.fluids.empty() && o.shape != ObstacleShape::Mesh) continue;
            // A map's height lifts the surface a cloth vertex meets: the boxes grow by it.
            const Real lift = cloth_meshes && o.map ? o.map->maxHeight({0, 0}, {1, 1}) : Real(0);
            obstacle_first[k] = hash_->triangles().addStatic(
                o.vertices, o.triangles,
                hash_->epsilon() + (cloth_meshes ? cloth_reach + lift : 0));
            has_triangles = true;
        }
    }
    cloths_.reserve(scene_.cloths.size());
    for (const ClothDesc& d : scene_.cloths)
        cloths_.emplace_back(d.name, buildCloth(scene_, d), d.integrator.on_instability,
                             d.integrator.dt);
    // The cloths' `maps` (thesis sec. 6.4), read even without a contact stage so that a
    // file that is no PNG is reported whatever the scene holds.
    std::vector<std::shared_ptr<const contact::SurfaceMap>> cloth_maps;
    for (const ClothDesc& d : scene_.cloths)
        cloth_maps.push_back(loadSurfaceMap(scene_, d.maps, d.where, "cloth \"" + d.name + "\""));
    for (const FluidDesc& d : scene_.fluids)
        fluids_.push_back({d.name, buildFluid(d, obstacles_, hash_.get())});
    // Only stages this scene has are created, so report.json lists only those.
    if (!cloths_.empty()) cloth_stage_ = stages_.slot("cloth");
    if (!fluids_.empty()) {
        neighbour_stage_ = stages_.slot("neighbours");
        fluid_stage_ = stages_.slot("fluid");
    }
    for (FluidObject& f : fluids_) fluid_views_.push_back(f.fluid.get());
    if (SelfContactStage::needed(scene_))
        self_contact_ = std::make_unique<SelfContactStage>(scene_, cloths_, stages_);
    // Something to collide: a fluid and a cloth or an obstacle with triangles. The
    // particle class of the hash (sec. 5.3.3.2) is the largest SPH radius.
    if (hash_ && has_triangles && !fluids_.empty()) {
        Real r = 0;
        for (const FluidDesc& d : scene_.fluids) r = std::max(r, d.settings.radius);
        hash_->setParticleRadius(r);
        contact_ = std::make_unique<ContactStage>(*hash_, obstacles_, obstacle_first, scene_.cloths,
                                                  cloths_, scene_.fluids, stages_);
        contact_->setClothMaps(cloth_maps, cloths_);
    }
    // A cloth and an obstacle: cloth contact (scene/cloth_contact_stage.h).
    if (!cloths_.empty() && !obstacles_.empty())
        cloth_contact_ = std::make_unique<ClothContactStage>(
            hash_.get(), obstacles_, obstacle_first, scene_.cloths, stages_);
    if (scene_.output.surface && !fluids_.empty()) {
        surface::SurfaceSettings s;
        s.voxel = scene_.output.surface_resolution;
        s.visibility = scene_.output.visibility;
        s.field = scene_.output.surface_field == SurfaceField::Thesis
                      ? surface::FieldKind::Thesis
                      : surface::FieldKind::ZhuBridson;
        // One surface for every fluid: the widest support, the first fluid's spacing.
        for (const FluidDesc& d : scene_.fluids) s.support = std::max(s.support, d.settings.radius);
        s.spacing = scene_.fluids.front().emitters.empty()
                        ? s.support / 2
                        : scene_.fluids.front().emitters.front().settings.spacing;
        surface_ = std::make_unique<surface::SurfaceExtractor>(s);
        surface_stage_ = stages_.slot("surface");
    }
}

void World::extractSurface(FrameRecord& record) {
    ScopedStage stage(stages_, surface_stage_);
    surface_particles_.clear();
    for (const FluidObject& f : fluids_)
        surface_particles_.insert(surface_particles_.end(), f.fluid->positions().begin(),
                                  f.fluid->positions().end());
    // Membranes as triangle views: every cloth and every bounded obstacle; a plane as a
    // square reaching past the liquid by twice the support on every side.
    static const std::vector<spatial::TriangleIndices> kQuad = {{0, 1, 2}, {0, 2, 3}};
    std::vector<surface::TriangleView> membranes;
    for (const ClothObject& c : cloths_)
        membranes.push_back({&c.cloth().positions(), &c.cloth().triangles()});
    AABB box;
    for (const Vec3& p : surface_particles_) box.expand(p);
    plane_quads_.clear();
    for (const Obstacle& o : obstacles_) {
        if (!o.triangles.empty()) {
            membranes.push_back({&o.vertices, &o.triangles});
        } else if (o.shape == ObstacleShape::Plane && !box.empty()) {
            const Vec3 n = o.normal.normalized();
            const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
            const Vec3 c = box.center() - n.dot(box.center() - o.point) * n;
            const Real half = 0.5 * box.size().norm() + 2 * surface_->settings().support;
            plane_quads_.push_back({c - half * u - half * w, c + half * u - half * w,
                                    c + half * u + half * w, c - half * u + half * w});
        }
    }
    for (const Vec3Array& q : plane_quads_) membranes.push_back({&q, &kQuad});
    const surface::SurfaceStats& st =
        surface_->extract(*hash_, surface_particles_, membranes, surface_mesh_);
    record.surface = SurfaceFrameRecord{st.triangles, st.volume, st.volume_uncorrected,
                                        st.samples_evaluated, st.samples_corrected};
}

long long World::steps() const {
    long long n = 0;
    for (const auto& c : cloths_) n = std::max(n, c.steps());
    for (const auto& f : fluids_) n = std::max(n, f.steps);
    return n;
}

void World::applyPolicy(ClothObject* c, const StepStatus& st) {
    const std::string where = st.message();
    if (c == nullptr) throw InstabilityError(where + "; " + st.advice);
    switch (c->policy()) {
        case cloth::OnInstability::Stop:
            throw InstabilityError(
                where + "; lower dt, add a velocity filter, or set `on_instability implicit`");
        case cloth::OnInstability::HalveDt:
            if (st.dt / 2 < kSmallestDt)
                throw InstabilityError(where + "; halving dt did not help (dt < 1e-9 s)");
            c->setDt(st.dt / 2);
            events_.push_back(where + "; dt halved to " + fmt(c->dt()) + " s");
            return;
        case cloth::OnInstability::Implicit: {
            if (cloth::isImplicit(c->cloth().settings().kind))
                throw InstabilityError(where + "; the implicit integrator could not recover");
            cloth::IntegratorSettings s = c->cloth().settings();
            s.kind = cloth::IntegratorKind::BackwardEuler;
            s.filter = 0;
            c->cloth().setSettings(s);
            events_.push_back(where + "; switched to backward_euler");
            return;
        }
    }
}

void World::predictCloths(Real t_end, FrameRecord& record) {
    ScopedStage stage(stages_, cloth_stage_);
    const Vec3& g = scene_.gravity;
    for (ClothObject& c : cloths_) {
        c.beginStep();
        for (;;) {
            const StepStatus st = c.predict(t_end, g, record.error_estimate);
            if (st.ok) break;
            applyPolicy(&c, st);  // throws, or changes the cloth so the sub-step can be retried
        }
    }
}

void World::predictFluids(Real h) {
    Stopwatch watch;
    double neighbours = 0;
    for (FluidObject& f : fluids_) {
        const double before = f.fluid->neighbourSeconds();
        f.fluid->predict(h, scene_.gravity);
        neighbours += f.fluid->neighbourSeconds() - before;
    }
    stages_.add(neighbour_stage_, neighbours);
    stages_.add(fluid_stage_, watch.seconds() - neighbours);
}

void World::commit() {
    if (!fluids_.empty()) {
        ScopedStage stage(stages_, fluid_stage_);
        for (FluidObject& f : fluids_) {
            const StepStatus st = f.fluid->commit();
            if (!st.ok) applyPolicy(nullptr, st);
            ++f.steps;
        }
    }
    for (ClothObject& c : cloths_) c.commit();
}

FrameRecord World::advanceFrame() {
    FrameRecord record;
    record.index = frame_ + 1;
    const Real t_end = (frame_ + 1) * frame_dt_;
    Stopwatch wall;
    const Vec3& g = scene_.gravity;
    // The coupling clock runs from the frame start over [t0, t0 + frame_dt], as every
    // fluid's own clock does, so that a fluid alone takes exactly the steps of
    // Fluid::advance; the frame then ends exactly at t_end.
    const Real t0 = t_end - frame_dt_, end = t0 + frame_dt_;
    const Real tolerance = 1e-12 * std::max<Real>(1, std::abs(end));
    for (ClothObject& c : cloths_) c.beginFrame();
    for (FluidObject& f : fluids_) f.fluid->beginFrame(t0, frame_dt_);
    Real t = t0;
    while (t < end - tolerance) {
        // The coupling step: the smallest step any fluid asks for, to the frame end.
        Real h = end - t;
        if (!fluids_.empty()) {
            ScopedStage stage(stages_, fluid_stage_);
            for (FluidObject& f : fluids_) {
                Real dt = h;
                const StepStatus st = f.fluid->proposeDt(g, dt);
                if (!st.ok) applyPolicy(nullptr, st);
                h = std::min(h, dt);
            }
        }
        // A cloth near an obstacle takes one of its own sub-steps per coupling step.
        if (cloth_contact_) h = std::min(h, cloth_contact_->stepLimit(cloths_, end - t, g));
        // Cloth contact sees every cloth sub-step's path: h is at most the cloths' dt.
        if (self_contact_)
            for (const ClothObject& c : cloths_) h = std::min(h, c.dt());
        const Real t1 = t + h;
        if (contact_) contact_->applyImpulses(cloths_, h);
        if (!cloths_.empty()) predictCloths(t1 >= end - tolerance ? t_end : t1, record);
        if (contact_) contact_->restoreForces(cloths_);
        if (contact_) contact_->placeSamples(cloths_, fluid_views_, h);
        if (!fluids_.empty()) predictFluids(h);
        // The contact stages correct the predicted states, before they are committed:
        // cloth against obstacles first, then cloth against cloth, then the particles.
        if (cloth_contact_) cloth_contact_->run(cloths_, h);
        if (self_contact_) self_contact_->run(cloths_, h);
        if (contact_) contact_->run(cloths_, fluid_views_, h);
        commit();
        t = t1;
        ++coupling_steps_;
        ++record.coupling_steps;
    }
    for (FluidObject& f : fluids_) {
        const fluid::FrameStats st = f.fluid->endFrame();
        record.fluids.push_back({f.name, int(st.particles), st.steps, st.dt_min, st.dt_max,
                                 st.max_density_error, st.mean_density_error});
        record.kinetic_energy += f.fluid->kineticEnergy();
        record.potential_energy += f.fluid->potentialEnergy(g);
    }
    std::vector<long long> cloth_contacts;
    if (cloth_contact_) cloth_contact_->takeFrameCounts(cloth_contacts);
    for (const ClothObject& c : cloths_) {
        ClothFrameRecord cr;
        cr.name = c.name(), cr.steps = c.frameSteps();
        cr.dt_min = c.frameDtMin(), cr.dt_max = c.frameDtMax();
        if (cloth_contact_) cr.contacts = cloth_contacts[record.cloths.size()];
        record.cloths.push_back(std::move(cr));
        record.kinetic_energy += c.cloth().kineticEnergy();
        record.potential_energy += c.cloth().potentialEnergy(g);
        record.max_strain = std::max(record.max_strain, c.cloth().maxStrain());
    }
    if (self_contact_) self_contact_->endFrame(cloths_, record.cloths);
    if (contact_) {
        long long contacts = 0, leaks = 0;
        contact_->takeFrameCounts(contacts, leaks);
        record.contacts = contacts, record.leaks = leaks;
    }
    if (surface_) extractSurface(record);
    ++frame_;
    record.time = t_end;
    record.wall_seconds = wall.seconds();
    return record;
}

void World::saveCheckpoint(BinaryWriter& out) const {
    out.i64(frame_), out.i64(coupling_steps_);
    out.u64(events_.size());
    for (const std::string& e : events_) out.string(e);
    out.u64(cloths_.size());
    for (const ClothObject& c : cloths_) out.string(c.name()), c.saveCheckpoint(out);
    out.u64(fluids_.size());
    for (const FluidObject& f : fluids_)
        out.string(f.name), out.i64(f.steps), f.fluid->saveCheckpoint(out);
    out.boolean(contact_ != nullptr);
    if (contact_) contact_->saveCheckpoint(out);
}

void World::loadCheckpoint(BinaryReader& in) {
    const long long frame = in.i64(), coupling = in.i64();
    if (frame < 0 || frame > scene_.frameCount())
        throw corruptData("frame ", frame, " is outside the scene's 0..", scene_.frameCount());
    const std::uint64_t events = in.u64();
    std::vector<std::string> ev;
    for (std::uint64_t k = 0; k < events; ++k) ev.push_back(in.string());
    if (in.u64() != cloths_.size()) throw corruptData("the number of cloths differs");
    for (ClothObject& c : cloths_) {
        if (in.string() != c.name()) throw corruptData("cloth \"", c.name(), "\" is missing");
        c.loadCheckpoint(in);
    }
    if (in.u64() != fluids_.size()) throw corruptData("the number of fluids differs");
    for (FluidObject& f : fluids_) {
        if (in.string() != f.name) throw corruptData("fluid \"", f.name, "\" is missing");
        f.steps = in.i64();
        f.fluid->loadCheckpoint(in);
    }
    if (in.boolean() != (contact_ != nullptr)) throw corruptData("the contact stage differs");
    if (contact_) contact_->loadCheckpoint(in);
    frame_ = int(frame), coupling_steps_ = coupling;
    events_ = std::move(ev);
}

}  // namespace tomato
