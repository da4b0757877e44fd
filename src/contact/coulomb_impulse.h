#pragma once
// The impulse of one contact between two bodies with Coulomb friction (thesis sec. 6.3):
// along the normal, eq. 6.12's momentum exchange keeping `restitution` of the approach
// speed (0: inelastic, 1: elastic); across it, eq. 6.13's tangential friction as a Coulomb
// cone. Shared by the particle response (contact_solver.h) and the response of cloth
// vertices to obstacles (cloth_obstacle_contact.h), so both follow one friction law.
#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace tomato::contact {

// The impulse on body 1 (body 2 receives its opposite), from
//   v_rel: body 1's velocity relative to body 2 at the contact point,
//   n: the unit contact normal, pointing to body 1's side,
//   inverse_mass_sum: 1/m1 + 1/m2 (an immovable body counts 0).
// Nothing when the bodies separate (v_rel . n >= 0). The slip is removed (stick) when that
// takes at most static_friction times the normal impulse, else reduced by dynamic_friction
// times it, never reversed.
inline Vec3 coulombImpulse(const Vec3& v_rel, const Vec3& n, Real inverse_mass_sum,
                           Real restitution, Real static_friction, Real dynamic_friction) {
    if (!(inverse_mass_sum > 0)) return Vec3::Zero();
    const Real vn = v_rel.dot(n);
    if (!(vn < 0)) return Vec3::Zero();
    const Real jn = -(1 + restitution) * vn / inverse_mass_sum;
    const Vec3 v_slip = v_rel - vn * n;
    const Real slip = v_slip.norm();
    Real jt = 0;
    if (slip > 0) {
        const Real stick = slip / inverse_mass_sum;
        jt = stick <= static_friction * jn ? stick : std::min(dynamic_friction * jn, stick);
    }
    return jn * n - (slip > 0 ? Vec3(jt * v_slip / slip) : Vec3::Zero());
}

}  // namespace tomato::contact
