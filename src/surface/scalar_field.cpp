#include "surface/scalar_field.h"

#include <cmath>

#include "core/error.h"

namespace tomato::surface {

FieldParameters calibrateField(FieldKind kind, Real support, Real spacing) {
    if (!(support > 0) || !(spacing > 0))
        throw InputError("surface field: support and particle spacing must be > 0");
    FieldParameters f;
    f.kind = kind;
    f.support = support;
    // The half lattice z <= 0 of spacing s, seen from (0, 0, s/2): the height at which a
    // flat layer's surface should be (eq. 7.1's sum there is alpha; the Zhu-Bridson mean
    // there gives r_p).
    const Vec3 x(0, 0, spacing / 2);
    const int n = int(std::ceil(support / spacing)) + 1;
    FieldSums s;
    f.iso = 0;
    f.particle_radius = 1;  // any value: only the sums are used below
    const Real inv_h2 = 1 / (support * support);
    for (int k = -n; k <= 0; ++k)
        for (int j = -n; j <= n; ++j)
            for (int i = -n; i <= n; ++i) {
                const Vec3 p(i * spacing, j * spacing, k * spacing);
                const Real d2 = (p - x).squaredNorm();
                if (d2 < support * support) s.add(f, inv_h2, d2, p, 0);
            }
    if (kind == FieldKind::Thesis) {
        f.iso = s.sum;
    } else {
        const Real mean_z = s.wz / s.sum;
        f.particle_radius = x.z() - mean_z;
    }
    return f;
}

}  // namespace tomato::surface
