#pragma once
// Air friction against the surrounding medium (Tu-Terzopoulos style viscous drag, used in
// every experiment of thesis sec. 4.4.2.3): f_i = -c (v_i - w), with w the medium
// velocity (Material::wind; zero for still air). Linear in v, so df_i/dv_i = -c I. The
// per-vertex coefficient c (Material::air_friction, N s/m) is isotropic: a simple model
// that damps swinging and lets wind push the cloth.
#include "core/types.h"

namespace tomato::cloth {

inline Vec3 airFriction(Real c, const Vec3& v, const Vec3& wind) { return -c * (v - wind); }

}  // namespace tomato::cloth
