#pragma once
// Run-time state of one cloth that an integrator advances: positions, velocities and the
// history a multistep method needs (BDF2 keeps the previous step).
#include "core/types.h"

namespace tomato::cloth {

struct ClothState {
    Vec3Array x, v;
    Vec3Array x_prev, v_prev;  // state one step ago (BDF2); valid when has_history
    bool has_history = false;
};

}  // namespace tomato::cloth
