#pragma once
// World: the run-time state built from a SceneDesc, holding only the parts the scene
// needs (docs/architecture.md "The pipeline": no fluid, no SPH stage and no hash; nothing to
// collide, no broad phase). It advances frame by frame in coupling steps of length h
// that land exactly on the frame time, h = min(each fluid's step, the frame end); the
// contact stage's step limit joins that minimum when it exists. Inside each h:
//   1. each cloth predicts: its own sub-steps to t + h (ClothObject::predict);
//   2. each fluid predicts its step (Fluid::predict);
//   2b. cloth against cloth and itself, when a cloth has self-contact or the scene has
//      two cloths (scene/self_contact_stage.h): the cloths' paths corrected by CCD,
//      impulses and rigid impact zones; h is then at most the smallest cloth dt;
//   3. the contact stage, when the scene has one (scene/contact_stage.h): broad phase,
//      CCD and response correct the fluids' predictions; the cloths' shares of the
//      impulses act on them over the next coupling step; a leak check counts what got
//      through;
//   4. commit: every object accepts its prediction, or reports a failed StepStatus
//      to the one failure policy (applyPolicy).
// After the frame's last step, when the scene asks for `output { surface }` and has a
// fluid: the fluid surface (thesis ch. 7, surface/surface_extractor.h), from the World's
// hash, with the cloths and obstacles as membranes.
// Each stage is timed into stages().
//
// The World owns the scene's one hierarchical hash, made only when the scene has a
// fluid (its neighbour lists; the broad phase of the contact stage uses it too),
// and the obstacles, static geometry every cloth and fluid sees; their triangles are
// registered in the hash as static triangles.
//
// A caller may read every object's state between frames and may touch only the cloths'
// external-force buffers and drag forces (the studio's vertex picking).
#include <memory>
#include <string>
#include <vector>

#include "core/binary_stream.h"
#include "core/step_status.h"
#include "core/timer.h"
#include "fluid/fluid.h"
#include "scene/cloth_contact_stage.h"
#include "scene/cloth_object.h"
#include "scene/contact_stage.h"
#include "scene/obstacles.h"
#include "scene/run_report.h"
#include "scene/scene_desc.h"
#include "scene/self_contact_stage.h"
#include "spatial/hierarchical_hash.h"
#include "surface/surface_extractor.h"

namespace tomato {

class World {
  public:
    struct FluidObject {
        std::string name;
        std::unique_ptr<fluid::Fluid> fluid;
        long long steps = 0;
    };

    // Builds every object the scene asks for; throws InputError (bad mesh, bad pins).
    explicit World(const SceneDesc& scene);
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    // Advances every object to the next frame time and returns that frame's record.
    // Throws InstabilityError with a message naming the object, its step, the time, dt
    // and the predicted largest stable dt when an object goes unstable under
    // `on_instability stop` (or cannot be rescued by the other policies).
    FrameRecord advanceFrame();

    int frame() const { return frame_; }  // frames completed
    Real time() const { return frame_ * frame_dt_; }
    Real frameDt() const { return frame_dt_; }
    long long steps() const;  // steps of the finest object
    long long couplingSteps() const { return coupling_steps_; }
    const std::vector<ClothObject>& cloths() const { return cloths_; }
    std::vector<ClothObject>& cloths() { return cloths_; }
    const std::vector<FluidObject>& fluids() const { return fluids_; }
    const std::vector<Obstacle>& obstacles() const { return obstacles_; }
    // The scene's hierarchical hash; null when the scene has nothing that needs it.
    const spatial::HierarchicalHash* hash() const { return hash_.get(); }
    // The contact stage; null when the scene has nothing to collide.
    const ContactStage* contactStage() const { return contact_.get(); }
    // The cloth–cloth and self-contact stage; null when the scene has none.
    const SelfContactStage* selfContactStage() const { return self_contact_.get(); }
    // The cloth-obstacle contact stage; null when no cloth can meet an obstacle.
    const ClothContactStage* clothContactStage() const { return cloth_contact_.get(); }
    const StageTimes& stages() const { return stages_; }
    StageTimes& stages() { return stages_; }
    const std::vector<std::string>& events() const { return events_; }
    // The fluid surface of the last frame; null when the scene extracts none.
    const surface::SurfaceMesh* surfaceMesh() const { return surface_ ? &surface_mesh_ : nullptr; }
    const SceneDesc& scene() const { return scene_; }

    // The state between frames, for checkpoints (scene/checkpoint.h owns the format):
    // counters, events, then each cloth and fluid by name. loadCheckpoint throws
    // CorruptData when the data does not fit this World's objects. The hash holds nothing
    // a later step reads (it is rebuilt from the positions every step).
    void saveCheckpoint(BinaryWriter& out) const;
    void loadCheckpoint(BinaryReader& in);

  private:
    void predictCloths(Real t_end, FrameRecord& record);
    void predictFluids(Real h);
    void commit();
    void extractSurface(FrameRecord& record);
    // The one failure policy: throws InstabilityError for `stop` (and for fluids, which
    // have no other), or changes the cloth (halved dt, implicit integrator) and records
    // an event so that the failed sub-step can be taken again.
    void applyPolicy(ClothObject* cloth, const StepStatus& status);

    SceneDesc scene_;
    Real frame_dt_;
    int frame_ = 0;
    long long coupling_steps_ = 0;
    std::vector<Obstacle> obstacles_;
    std::unique_ptr<spatial::HierarchicalHash> hash_;  // before fluids_: they point at it
    std::vector<ClothObject> cloths_;
    std::vector<FluidObject> fluids_;
    StageTimes stages_;
    std::unique_ptr<ContactStage> contact_;  // after stages_ and hash_: it points at them
    // Cloth against cloth and itself; only when a scene needs it (after cloths_ and stages_).
    std::unique_ptr<SelfContactStage> self_contact_;
    std::unique_ptr<ClothContactStage> cloth_contact_;  // likewise
    std::vector<fluid::Fluid*> fluid_views_;
    std::size_t cloth_stage_ = 0, fluid_stage_ = 0, neighbour_stage_ = 0;
    std::vector<std::string> events_;
    std::unique_ptr<surface::SurfaceExtractor> surface_;  // only with output { surface }
    surface::SurfaceMesh surface_mesh_;
    std::size_t surface_stage_ = 0;
    Vec3Array surface_particles_;
    // Planes as membranes: a square under the liquid, rebuilt each frame.
    std::vector<Vec3Array> plane_quads_;
};

}  // namespace tomato
