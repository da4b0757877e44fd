#pragma once
// The viewport's camera: orbits about a target (yaw, pitch), pans the target in the
// image plane and zooms by distance. Starts from the scene's camera, or frames the
// scene's bounds when it has none; the scene's own camera is never changed by it.
#include "core/aabb.h"
#include "render/renderer.h"
#include "scene/scene_desc.h"

namespace tomato::studio {

class OrbitCamera {
  public:
    void lookFrom(const CameraDesc& camera);
    void frame(const AABB& bounds, Real fov_degrees = 40);

    void orbit(Real dx_px, Real dy_px);               // drag: 0.3 degree per pixel
    void pan(Real dx_px, Real dy_px, int height_px);  // the target follows the cursor
    void zoom(Real steps);                            // wheel steps, > 0 comes closer

    Vec3 eye() const;
    const Vec3& target() const { return target_; }
    Real distance() const { return distance_; }
    render::View view(Real aspect) const;

  private:
    Vec3 target_ = Vec3::Zero();
    Real distance_ = 3, yaw_ = 0, pitch_ = 0.3, fov_ = 45;  // radians but fov (degrees)
};

}  // namespace tomato::studio
