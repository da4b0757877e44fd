#pragma once
// One cloth of the World and its part of the coupled step (docs/architecture.md "The pipeline",
// stage 2): inside a coupling step [t, t + h] the cloth takes as many equal sub-steps of
// at most its own dt as h needs (explicit integrators), or steps of h when its dt is
// larger (implicit ones), so that it lands exactly on t + h.
//
// predict() stops at the first sub-step that fails, with the cloth restored to that
// sub-step's start, and returns the failure; the World applies `on_instability` (it may
// halve dt() or switch the integrator) and calls predict() again, which resumes from
// time(). commit() accepts the coupling step; between the two a contact stage may read
// startPositions() (the vertices at t) and correct the predicted state.
#include <string>

#include "cloth/cloth.h"
#include "cloth/cloth_settings.h"
#include "core/step_status.h"

namespace tomato {

class ClothObject {
  public:
    ClothObject(std::string name, cloth::Cloth cloth, cloth::OnInstability policy, Real dt)
        : name_(std::move(name)), cloth_(std::move(cloth)), policy_(policy), dt_(dt) {}

    // Starts a frame: the next sub-step is the frame's first (its error estimate is
    // taken there) and the frame's step count restarts.
    void beginFrame() {
        first_of_frame_ = true;
        frame_steps_ = 0;
        frame_dt_min_ = frame_dt_max_ = 0;
    }
    // Begins a coupling step from time(): remembers the vertices at its start.
    void beginStep() { x_start_ = cloth_.positions(); }
    // Sub-steps from time() to t_end. `error_estimate` is raised to the step-doubling
    // estimate of the frame's first sub-step.
    StepStatus predict(Real t_end, const Vec3& gravity, Real& error_estimate);
    void commit() {}

    const std::string& name() const { return name_; }
    cloth::Cloth& cloth() { return cloth_; }
    const cloth::Cloth& cloth() const { return cloth_; }
    cloth::OnInstability policy() const { return policy_; }
    Real dt() const { return dt_; }  // the largest sub-step, s
    void setDt(Real dt) { dt_ = dt; }
    Real time() const { return time_; }
    long long steps() const { return steps_; }
    int frameSteps() const { return frame_steps_; }
    Real frameDtMin() const { return frame_dt_min_; }
    Real frameDtMax() const { return frame_dt_max_; }
    const Vec3Array& startPositions() const { return x_start_; }

    // The object's clock, dt (halve_dt may have changed it) and the cloth's own state,
    // for checkpoints between frames (scene/checkpoint.h).
    void saveCheckpoint(BinaryWriter& out) const {
        out.real(dt_), out.real(time_), out.i64(steps_);
        cloth_.saveCheckpoint(out);
    }
    void loadCheckpoint(BinaryReader& in) {
        dt_ = in.real(), time_ = in.real(), steps_ = in.i64();
        cloth_.loadCheckpoint(in);
    }

  private:
    std::string name_;
    cloth::Cloth cloth_;
    cloth::OnInstability policy_;
    Real dt_;
    Real time_ = 0;
    long long steps_ = 0;
    int frame_steps_ = 0;
    Real frame_dt_min_ = 0, frame_dt_max_ = 0;
    bool first_of_frame_ = true;
    Vec3Array x_start_;
};

}  // namespace tomato
