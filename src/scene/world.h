#pragma once
// World: the run-time state built from a SceneDesc, holding only the parts the scene
// needs (DESIGN.md "The pipeline": no fluid, no SPH stage; nothing to collide, no broad
// phase). It advances frame by frame; each object sub-steps with its own dt so that it
// lands exactly on the frame time, and each pipeline stage is timed into stages().
//
// A caller may read every object's state between frames and may touch only the cloths'
// external-force buffers and drag forces (the studio's vertex picking).
#include <memory>
#include <string>
#include <vector>

#include "cloth/cloth.h"
#include "core/timer.h"
#include "fluid/fluid.h"
#include "scene/run_report.h"
#include "scene/scene_desc.h"

namespace tomato {

class World {
public:
    struct ClothObject {
        std::string name;
        cloth::Cloth cloth;
        cloth::OnInstability on_instability;
        Real dt;               // current step, s (halved by on_instability halve_dt)
        Real time = 0;         // simulated time of this object, s
        long long steps = 0;
    };

    struct FluidObject {
        std::string name;
        std::unique_ptr<fluid::Fluid> fluid;
        long long steps = 0;
    };

    // Builds every object the scene asks for; throws InputError (bad mesh, bad pins).
    explicit World(const SceneDesc& scene);

    // Advances every object to the next frame time and returns that frame's record.
    // Throws InstabilityError with a message naming the object, step, time, dt and the
    // predicted largest stable dt when an object goes unstable under `on_instability stop`
    // (or cannot be rescued by the other policies).
    FrameRecord advanceFrame();

    int frame() const { return frame_; }            // frames completed
    Real time() const { return frame_ * frame_dt_; }
    Real frameDt() const { return frame_dt_; }
    long long steps() const;                         // steps of the finest object
    const std::vector<ClothObject>& cloths() const { return cloths_; }
    std::vector<ClothObject>& cloths() { return cloths_; }
    const std::vector<FluidObject>& fluids() const { return fluids_; }
    const StageTimes& stages() const { return stages_; }
    StageTimes& stages() { return stages_; }
    const std::vector<std::string>& events() const { return events_; }
    const SceneDesc& scene() const { return scene_; }

private:
    void advanceCloth(ClothObject& c, Real t_end, FrameRecord& record);

    SceneDesc scene_;
    Real frame_dt_;
    int frame_ = 0;
    std::vector<ClothObject> cloths_;
    StageTimes stages_;
    std::vector<FluidObject> fluids_;
    std::size_t cloth_stage_ = 0, fluid_stage_ = 0;
    std::vector<std::string> events_;
};

}  // namespace tomato
