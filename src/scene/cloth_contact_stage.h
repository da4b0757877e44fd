#pragma once
// The World's cloth-obstacle contact stage (thesis sec. 6.2-6.4; docs/contact.md "Cloth
// against obstacles"), made when a scene has a cloth and an obstacle. Each coupling step
// [t, t + h], after the cloths and fluids predicted and before the particle contact stage:
//   broad phase: a cloth whose swept box meets no obstacle is skipped; otherwise each
//     vertex path x(t) -> predicted x(t + h) near a mesh obstacle gets its candidate
//     triangles from the World's hierarchical hash (the obstacles' static triangles,
//     their boxes grown by the cloths' thickness); boxes, planes and spheres are tested
//     analytically (boxes stay out of the hash on purpose, as for the fluid);
//   contact: contact::ClothObstacleContact resolves every vertex, and the cloth takes the
//     corrected vertices (cloth::Cloth::correctVertex). A mesh obstacle's `maps` act on
//     the vertices there (holes, friction, height; docs/contact.md "Maps").
// Timed into the stage "cloth_contact". The stage keeps nothing from one step to the next
// but its per-frame counts, which are taken at every frame's end (nothing to checkpoint).
//
// The step limit: contact sees a vertex's path over the coupling step as one straight
// segment, so a cloth near an obstacle takes exactly one of its own sub-steps per coupling
// step (stepLimit bounds h by the cloth's dt, split evenly to the frame's end). A cloth
// far from every obstacle keeps its sub-steps inside a long coupling step, and the fluid
// its own steps.
#include <memory>
#include <vector>

#include "contact/cloth_obstacle_contact.h"
#include "core/timer.h"
#include "scene/cloth_object.h"
#include "scene/obstacles.h"
#include "spatial/hierarchical_hash.h"

namespace tomato {

class ClothContactStage {
  public:
    // obstacle_first[k]: the hash id of obstacle k's first static triangle (-1: none);
    // `hash` may be null when no obstacle is a mesh.
    ClothContactStage(spatial::HierarchicalHash* hash, const std::vector<Obstacle>& obstacles,
                      const std::vector<Index>& obstacle_first,
                      const std::vector<ClothDesc>& cloths, StageTimes& stages);

    // The longest coupling step from t that contact allows, `remaining` being the time to
    // the frame's end: `remaining` when no cloth can reach an obstacle within it, else an
    // even split of it into steps no longer than the nearest cloths' dt.
    Real stepLimit(const std::vector<ClothObject>& cloths, Real remaining,
                   const Vec3& gravity) const;

    // Broad phase, narrow phase and response of the step of length h (cloths predicted).
    void run(std::vector<ClothObject>& cloths, Real h);

    // Each cloth's contacts since the last call (one frame's `contacts`).
    void takeFrameCounts(std::vector<long long>& contacts) {
        contacts = frame_contacts_;
        std::fill(frame_contacts_.begin(), frame_contacts_.end(), 0);
    }
    long long totalContacts() const { return total_contacts_; }
    long long totalUnresolved() const { return total_unresolved_; }

  private:
    spatial::HierarchicalHash* hash_;
    StageTimes& stages_;
    std::size_t slot_;
    contact::ClothObstacleContact solver_;
    std::vector<std::unique_ptr<contact::MappedSurface>> maps_;  // of the mapped meshes
    std::vector<Real> thickness_;                                // per cloth, m
    std::vector<long long> frame_contacts_;
    long long total_contacts_ = 0, total_unresolved_ = 0;
    // Per-step scratch, kept warm.
    std::vector<int> active_;
    Vec3Array near_start_, near_end_;
    std::vector<Index> near_index_;
    std::vector<spatial::CandidatePair> pairs_;
    std::vector<contact::VertexCorrection> corrections_;
};

}  // namespace tomato
