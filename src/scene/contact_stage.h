#pragma once
// The World's contact stage (docs/architecture.md "The pipeline", stages 4-5; thesis
// ch. 5-6), made only when a scene has a fluid and something it can hit (a cloth or an
// obstacle with triangles). Each coupling step [t, t + h], between predict and commit:
//   broad phase: the World's hierarchical hash holds every cloth's triangles swept from
//     its vertices at t to its predicted vertices at t + h, and the obstacles' static
//     triangles (registered once by the World); each particle path x(t) -> predicted
//     x(t + h) gets its candidate triangles;
//   contact: contact::ContactSolver corrects the predicted particles and accumulates the
//     cloths' shares of the impulses, which act as forces on the cloths over the next
//     coupling step (applyImpulses / restoreForces around the cloths' predict); then
//     contact::LeakCheck counts the particles whose final path still crosses a triangle.
// Both are timed into the stages "broad_phase" and "contact". Cloths and mesh obstacles
// with `maps` (sec. 6.4) are met through their MappedSurface: holes, height, friction.
#include <memory>
#include <vector>

#include "contact/contact_solver.h"
#include "contact/leak_check.h"
#include "core/binary_stream.h"
#include "core/timer.h"
#include "fluid/fluid.h"
#include "scene/cloth_object.h"
#include "scene/membrane_samples.h"
#include "scene/obstacles.h"
#include "spatial/hierarchical_hash.h"

namespace tomato {

class ContactStage {
  public:
    // obstacle_first[k]: the hash id of obstacle k's first static triangle (-1: none).
    // cloth_objects: the cloths as built (their vertices are where the membrane samples
    // are laid out, scene/membrane_samples.h).
    ContactStage(spatial::HierarchicalHash& hash, const std::vector<Obstacle>& obstacles,
                 const std::vector<Index>& obstacle_first, const std::vector<ClothDesc>& cloths,
                 const std::vector<ClothObject>& cloth_objects,
                 const std::vector<FluidDesc>& fluids, StageTimes& stages);

    // The cloths' decoded maps (null: none), laid on their meshes; once, before run().
    void setClothMaps(const std::vector<std::shared_ptr<const contact::SurfaceMap>>& maps,
                      const std::vector<ClothObject>& cloths);
    // Cloth k's map on its triangles, or null (for the cloth-vertex contact).
    const contact::MappedSurface* clothSurface(std::size_t k) const {
        return k < cloth_surfaces_.size() ? cloth_surfaces_[k].get() : nullptr;
    }
    // After the cloths predicted a step of length h, before the fluids do: each cloth's
    // boundary samples at its vertices at t, moving with its linear motion over the step,
    // become each fluid's moving samples (the membrane in the fluid's pressure). The
    // impulses the fluids give them join the contacts' in run().
    void placeSamples(const std::vector<ClothObject>& cloths,
                      const std::vector<fluid::Fluid*>& fluids, Real h);

    // Before the cloths predict a step of length h: last step's impulses become forces
    // I / h added to each cloth's external forces (so the momentum passed on is exactly I).
    void applyImpulses(std::vector<ClothObject>& cloths, Real h);
    // After the cloths predicted: their external forces as the caller had them.
    void restoreForces(std::vector<ClothObject>& cloths);
    // Broad phase, response and leak check of the step of length h (fluids predicted).
    void run(std::vector<ClothObject>& cloths, const std::vector<fluid::Fluid*>& fluids, Real h);

    // Totals since the last takeFrameCounts() (one frame's `contacts` and `leaks`).
    void takeFrameCounts(long long& contacts, long long& leaks) {
        contacts = frame_contacts_, leaks = frame_leaks_;
        frame_contacts_ = frame_leaks_ = 0;
    }
    // The impulse passed to all cloths since the last call (N s), and the time it spans.
    Vec3 takeClothImpulse(Real& seconds) {
        const Vec3 i = impulse_sum_;
        seconds = impulse_seconds_;
        impulse_sum_ = Vec3::Zero(), impulse_seconds_ = 0;
        return i;
    }
    long long totalContacts() const { return total_contacts_; }
    long long totalLeaks() const { return total_leaks_; }
    // The last step's cloth impulses (N s per vertex), before applyImpulses uses them:
    // the contacts' and the fluid pressure's on the membrane samples.
    const std::vector<Vec3Array>& clothImpulses() const { return impulses_; }
    // The fluid pressure's share of the impulse passed to all cloths since the last call
    // (N s; included in takeClothImpulse's). The pressure reaches the cloths through a
    // low-pass of time constant 0.03 s that keeps the momentum (run()).
    Vec3 takePressureImpulse() {
        const Vec3 i = pressure_sum_;
        pressure_sum_ = Vec3::Zero();
        return i;
    }
    // The fluid pressure's impulse the cloths have received but not passed on yet (N s).
    Vec3 pendingPressureImpulse() const {
        Vec3 sum = Vec3::Zero();
        for (const Vec3Array& p : pending_)
            for (const Vec3& i : p) sum += i;
        return sum;
    }
    // Membrane samples per fluid, all cloths together (0: the cloths carry none).
    Index sampleCount(std::size_t fluid) const {
        Index n = 0;
        if (fluid < samples_.size())
            for (const MembraneSamples& m : samples_[fluid]) n += m.size();
        return n;
    }

    // The state carried from one coupling step to the next (the impulses the cloths
    // receive in the next step, the weight-test sums and the totals), so that a resumed
    // run continues bit for bit (scene/checkpoint.h).
    void saveCheckpoint(BinaryWriter& out) const;
    void loadCheckpoint(BinaryReader& in);

  private:
    spatial::HierarchicalHash& hash_;
    StageTimes& stages_;
    std::size_t broad_slot_, contact_slot_;
    std::vector<contact::Membrane> static_membranes_;
    std::vector<std::unique_ptr<contact::MappedSurface>> obstacle_surfaces_, cloth_surfaces_;
    std::vector<Real> offsets_;  // per fluid: distance kept from a triangle hit, m
    std::vector<Real> cloth_static_friction_, cloth_dynamic_friction_;
    std::vector<Vec3Array> impulses_, saved_forces_;
    std::vector<char> applied_;
    std::vector<spatial::CandidatePair> pairs_;
    contact::ContactSolver solver_;
    contact::LeakCheck leaks_;
    std::vector<std::vector<MembraneSamples>> samples_;  // [fluid][cloth]
    std::vector<Real> sample_spacing_;                   // per fluid, m
    Vec3Array sample_x_, sample_v_;
    std::vector<Real> sample_psi_;
    // Per fluid: every cloth's samples where they were laid out, and their psi there
    // (computed by the fluid at the first placeSamples).
    std::vector<Vec3Array> rest_x_;
    std::vector<std::vector<Real>> rest_psi_;
    // Per cloth vertex, the fluid pressure's impulse not passed on yet (see run()).
    std::vector<Vec3Array> pending_;
    static constexpr Real kPressureSeconds = 0.03;
    Vec3 impulse_sum_ = Vec3::Zero(), pressure_sum_ = Vec3::Zero();
    Real impulse_seconds_ = 0;
    long long frame_contacts_ = 0, frame_leaks_ = 0, total_contacts_ = 0, total_leaks_ = 0;
};

}  // namespace tomato
