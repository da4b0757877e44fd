#include "scene/cloth_contact_stage.h"

#include <algorithm>
#include <cmath>

namespace tomato {

namespace {

contact::ObstacleKind kindOf(ObstacleShape s) {
    switch (s) {
        case ObstacleShape::Mesh:
            return contact::ObstacleKind::Mesh;
        case ObstacleShape::Box:
            return contact::ObstacleKind::Box;
        case ObstacleShape::Sphere:
            return contact::ObstacleKind::Sphere;
        case ObstacleShape::Plane:
            break;
    }
    return contact::ObstacleKind::Plane;
}

AABB boxOf(const Vec3Array& x) {
    AABB b;
    for (const Vec3& p : x) b.expand(p);
    return b;
}

}  // namespace

ClothContactStage::ClothContactStage(spatial::HierarchicalHash* hash,
                                     const std::vector<Obstacle>& obstacles,
                                     const std::vector<Index>& obstacle_first,
                                     const std::vector<ClothDesc>& cloths, StageTimes& stages)
    : hash_(hash), stages_(stages) {
    slot_ = stages_.slot("cloth_contact");
    std::vector<contact::ObstacleSurface> surfaces;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const Obstacle& o = obstacles[k];
        contact::ObstacleSurface s;
        s.kind = kindOf(o.shape);
        s.min = o.min, s.max = o.max, s.inside = o.inside;
        s.point = o.point, s.normal = o.normal;
        s.center = o.center, s.radius = o.radius;
        if (o.shape == ObstacleShape::Mesh) {
            s.vertices = &o.vertices;
            s.triangles = &o.triangles;
            s.first_triangle = hash_ ? obstacle_first[k] : -1;
            if (o.map) {
                // Its map laid on its UVs, as the particles' contact stage lays it.
                maps_.push_back(std::make_unique<contact::MappedSurface>(
                    o.map, contact::fileTexCoords(o.corner_uvs)));
                s.map = maps_.back().get();
                for (Index t = 0; t < s.map->triangleCount(); ++t)
                    s.max_lift = std::max(s.max_lift, s.map->maxHeight(t));
            }
        }
        s.static_friction = o.static_friction, s.dynamic_friction = o.dynamic_friction;
        surfaces.push_back(s);
    }
    solver_.setObstacles(std::move(surfaces));
    for (const ClothDesc& c : cloths) thickness_.push_back(c.thickness);
    frame_contacts_.assign(cloths.size(), 0);
}

Real ClothContactStage::stepLimit(const std::vector<ClothObject>& cloths, Real remaining,
                                  const Vec3& gravity) const {
    Real dt = std::numeric_limits<Real>::infinity();
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        const cloth::Cloth& c = cloths[k].cloth();
        // How far the cloth can get within `remaining`: its fastest vertex and gravity,
        // twice over for what its springs add. A cloth that may come that close to an
        // obstacle steps with it.
        Real v_max = 0;
        for (const Vec3& v : c.velocities()) v_max = std::max(v_max, v.norm());
        const Real margin =
            thickness_[k] + 2 * (v_max * remaining + gravity.norm() * remaining * remaining);
        const AABB box = boxOf(c.positions());
        bool near = false;
        for (int o = 0; o < int(solver_.obstacles().size()) && !near; ++o)
            near = solver_.mayMeet(o, box, margin);
        if (near) dt = std::min(dt, cloths[k].dt());
    }
    if (!(dt < remaining)) return remaining;
    const Real n = std::ceil(remaining / dt - 1e-9);
    return remaining / std::max<Real>(1, n);
}

void ClothContactStage::run(std::vector<ClothObject>& cloths, Real h) {
    ScopedStage stage(stages_, slot_);
    bool hash_ready = false;
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        ClothObject& object = cloths[k];
        const cloth::Cloth& c = object.cloth();
        const Vec3Array& x0 = object.startPositions();
        const Vec3Array& x1 = c.positions();
        if (x0.size() != x1.size()) continue;
        const Real thickness = thickness_[k];
        AABB swept = boxOf(x0);
        swept.expand(boxOf(x1));
        active_.clear();
        bool mesh = false;
        for (int o = 0; o < int(solver_.obstacles().size()); ++o)
            if (solver_.mayMeet(o, swept, thickness)) {
                active_.push_back(o);
                mesh |= solver_.obstacles()[std::size_t(o)].kind == contact::ObstacleKind::Mesh;
            }
        if (active_.empty()) continue;
        pairs_.clear();
        if (mesh && hash_) {
            // Only the vertices whose path comes near a mesh obstacle ask the hash.
            near_start_.clear(), near_end_.clear(), near_index_.clear();
            for (std::size_t i = 0; i < x0.size(); ++i) {
                AABB path;
                path.expand(x0[i]), path.expand(x1[i]);
                bool near = false;
                for (int o : active_)
                    near |=
                        solver_.obstacles()[std::size_t(o)].kind == contact::ObstacleKind::Mesh &&
                        solver_.reach(o, thickness).overlaps(path);
                if (!near) continue;
                near_start_.push_back(x0[i]), near_end_.push_back(x1[i]);
                near_index_.push_back(Index(i));
            }
            if (!near_index_.empty()) {
                if (!hash_ready) {
                    // Only the obstacles' static triangles, kept in their cells from step
                    // to step; the particle stage adds the cloths' triangles after this.
                    hash_->beginStep();
                    hash_->insertTriangles();
                    hash_ready = true;
                }
                hash_->collectVertexCandidates(near_start_, near_end_, pairs_);
                for (spatial::CandidatePair& p : pairs_)
                    p.point = near_index_[std::size_t(p.point)];
            }
        }
        corrections_.clear();
        contact::VertexPaths p;
        p.x_start = &x0, p.x_end = &x1, p.v = &c.velocities();
        p.inverse_masses = &c.forceModel().inverseMasses();
        p.thickness = thickness;
        const long long contacts = solver_.resolve(p, active_, pairs_, h, corrections_);
        for (const contact::VertexCorrection& q : corrections_)
            object.cloth().correctVertex(q.vertex, q.x, q.v);
        frame_contacts_[k] += contacts;
        total_contacts_ += contacts;
        total_unresolved_ += solver_.unresolved();
    }
}

}  // namespace tomato
