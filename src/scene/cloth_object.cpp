#include "scene/cloth_object.h"

#include <algorithm>
#include <cmath>

namespace tomato {

StepStatus ClothObject::predict(Real t_end, const Vec3& gravity, Real& error_estimate) {
    while (t_end - time_ > 1e-12 * std::max<Real>(1, t_end)) {
        // A whole number of equal sub-steps to t_end, none longer than dt.
        const Real remaining = t_end - time_;
        const Real n = std::ceil(remaining / dt_ - 1e-9);
        const Real h = remaining / std::max<Real>(1, n);
        if (first_of_frame_) {
            error_estimate = std::max(error_estimate, cloth_.errorEstimate(h, gravity));
            first_of_frame_ = false;
        }
        if (!cloth_.step(h, gravity)) {
            // The cloth restored the sub-step's start state.
            StepStatus st;
            st.ok = false;
            st.object = "cloth \"" + name_ + "\"";
            st.step = steps_ + 1;
            st.time = time_;
            st.dt = h;
            st.predicted_dt = cloth_.predictedMaxDt();
            st.reason =
                "went unstable with " + std::string(cloth::toString(cloth_.settings().kind));
            return st;
        }
        time_ = n <= 1 ? t_end : time_ + h;
        ++steps_;
        frame_dt_min_ = frame_steps_ ? std::min(frame_dt_min_, h) : h;
        frame_dt_max_ = std::max(frame_dt_max_, h);
        ++frame_steps_;
    }
    time_ = t_end;
    return StepStatus::success();
}

}  // namespace tomato
