#include "contact/segment_distance.h"

#include <algorithm>
#include <limits>

namespace tomato::contact {

SegmentPoints closestSegmentPoints(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b) {
    const Vec3 d1 = q - p, d2 = b - a, r = p - a;
    const Real e11 = d1.squaredNorm(), e22 = d2.squaredNorm(), f = d2.dot(r);
    // A length below this (relative to the coordinates) is a point: its direction is noise.
    const Real tiny = std::numeric_limits<Real>::min();
    Real s = 0, u = 0;
    if (e11 <= tiny && e22 <= tiny) {
        s = u = 0;
    } else if (e11 <= tiny) {
        s = 0, u = std::clamp(f / e22, Real(0), Real(1));
    } else {
        const Real c = d1.dot(r);
        if (e22 <= tiny) {
            u = 0, s = std::clamp(-c / e11, Real(0), Real(1));
        } else {
            const Real b12 = d1.dot(d2);
            // denom = e11 e22 sin^2(angle). Nearly parallel segments are treated as parallel
            // (s = 0, then clamped below): the formula's rounding would move s by about
            // u |r| / sin^2, which costs more distance than the exact parallel treatment
            // (at most |d1| sin) below sin = 1e-7.
            const Real denom = e11 * e22 - b12 * b12;
            s = denom > 1e-14 * e11 * e22
                    ? std::clamp((b12 * f - c * e22) / denom, Real(0), Real(1))
                    : 0;
            u = (b12 * s + f) / e22;
            if (u < 0) {
                u = 0, s = std::clamp(-c / e11, Real(0), Real(1));
            } else if (u > 1) {
                u = 1, s = std::clamp((b12 - c) / e11, Real(0), Real(1));
            }
        }
    }
    SegmentPoints out;
    out.s = s, out.u = u;
    out.on_first = p + s * d1;
    out.on_second = a + u * d2;
    return out;
}

}  // namespace tomato::contact
