#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace tomato::studio {

namespace {
constexpr Real kPi = 3.14159265358979323846;
constexpr Real kMaxPitch = 0.49 * kPi;  // short of the pole, where "up" is undefined
}  // namespace

void OrbitCamera::lookFrom(const CameraDesc& c) {
    target_ = c.target;
    const Vec3 d = c.eye - c.target;
    distance_ = std::max<Real>(d.norm(), 1e-3);
    pitch_ = std::clamp<Real>(std::asin(std::clamp<Real>(d.y() / distance_, -1, 1)), -kMaxPitch,
                              kMaxPitch);
    yaw_ = std::atan2(d.x(), d.z());
    fov_ = c.fov;
}

void OrbitCamera::frame(const AABB& bounds, Real fov_degrees) {
    fov_ = fov_degrees;
    const Vec3 c = bounds.empty() ? Vec3::Zero() : Vec3(bounds.center());
    const Real r = std::max<Real>(bounds.empty() ? 1.0 : 0.5 * bounds.size().norm(), 0.05);
    target_ = c;
    distance_ = r / std::sin(0.5 * fov_ * kPi / 180) * 1.1;
    yaw_ = 0.5;  // three-quarter view: folds show better than face on
    pitch_ = 0.35;
}

void OrbitCamera::orbit(Real dx, Real dy) {
    yaw_ -= dx * 0.3 * kPi / 180;
    pitch_ = std::clamp<Real>(pitch_ + dy * 0.3 * kPi / 180, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(Real dx, Real dy, int height_px) {
    const Vec3 forward = (target_ - eye()).normalized();
    const Vec3 right = forward.cross(Vec3(0, 1, 0)).normalized();
    const Vec3 up = right.cross(forward);
    // One pixel at the target's distance spans this many metres.
    const Real per_px = 2 * distance_ * std::tan(0.5 * fov_ * kPi / 180) / std::max(height_px, 1);
    target_ += (-dx * right + dy * up) * per_px;
}

void OrbitCamera::zoom(Real steps) {
    distance_ = std::max<Real>(distance_ * std::pow(0.9, steps), 1e-3);
}

Vec3 OrbitCamera::eye() const {
    return target_ + distance_ * Vec3(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_),
                                      std::cos(pitch_) * std::cos(yaw_));
}

render::View OrbitCamera::view(Real aspect) const {
    CameraDesc c;
    c.eye = eye();
    c.target = target_;
    c.up = Vec3(0, 1, 0);
    c.fov = fov_;
    return render::cameraView(c, aspect, 0.01 * distance_, 100 * distance_ + 10);
}

}  // namespace tomato::studio
