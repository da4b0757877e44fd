#include "fluid/emitter.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"

namespace tomato::fluid {

Emitter::Emitter(const EmitterSettings& s, const std::string& fluid_name, int index) : s_(s) {
    label_ = "fluid '" + fluid_name + "': emitter " + std::to_string(index + 1) + " (" +
             emitterName(s.kind) + ")";
    const Real sp = s.spacing;
    if (!(sp > 0) || !std::isfinite(sp))
        throw InputError(label_ + ": spacing must be > 0, got " + std::to_string(sp));
    auto fail_empty = [&](const std::string& why) {
        throw InputError(label_ + " produces no particles: " + why);
    };
    switch (s.kind) {
        case EmitterKind::Block: {
            const Vec3 size = s.max - s.min;
            int n[3];
            for (int a = 0; a < 3; ++a)
                n[a] = size[a] > 0 ? int(std::floor(size[a] / sp + 1e-9)) : 0;
            if (n[0] * n[1] * n[2] == 0)
                fail_empty("block " + std::to_string(size.x()) + " x " + std::to_string(size.y()) +
                           " x " + std::to_string(size.z()) + " m is thinner than the spacing " +
                           std::to_string(sp) + " m along some axis");
            lattice_.reserve(std::size_t(n[0]) * n[1] * n[2]);
            for (int k = 0; k < n[2]; ++k)
                for (int j = 0; j < n[1]; ++j)
                    for (int i = 0; i < n[0]; ++i)
                        lattice_.push_back(s.min + sp * Vec3(i + 0.5, j + 0.5, k + 0.5));
            break;
        }
        case EmitterKind::Sphere: {
            const int m = int(std::ceil(s.radius / sp));
            for (int k = -m; k <= m; ++k)
                for (int j = -m; j <= m; ++j)
                    for (int i = -m; i <= m; ++i) {
                        const Vec3 o = sp * Vec3(i, j, k);
                        if (o.norm() <= s.radius) lattice_.push_back(s.center + o);
                    }
            if (!(s.radius > 0) || lattice_.empty())
                fail_empty("radius " + std::to_string(s.radius) + " m");
            break;
        }
        case EmitterKind::Nozzle: {
            const Real len = s.direction.norm();
            if (!(len > 0)) throw InputError(label_ + ": direction must not be zero");
            if (!(s.speed > 0)) fail_empty("speed must be > 0, got " + std::to_string(s.speed));
            if (!(s.to >= s.from))
                fail_empty("pouring interval [" + std::to_string(s.from) + ", " +
                           std::to_string(s.to) + "] is empty");
            s_.direction = s.direction / len;
            // Disc of lattice points in the plane orthogonal to the axis.
            const Vec3 d = s_.direction;
            const Vec3 t1 =
                (std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(d).normalized();
            const Vec3 t2 = d.cross(t1);
            const int m = int(std::ceil(s.radius / sp));
            for (int j = -m; j <= m; ++j)
                for (int i = -m; i <= m; ++i) {
                    const Vec3 o = sp * (Real(i) * t1 + Real(j) * t2);
                    if (o.norm() <= s.radius) lattice_.push_back(o);
                }
            if (lattice_.empty())
                fail_empty("radius " + std::to_string(s.radius) +
                           " m holds no particle at spacing " + std::to_string(sp) + " m");
            layer_period_ = sp / s.speed;
            layers_ = int(std::floor((s.to - s.from) / layer_period_ + 1e-9)) + 1;
            break;
        }
    }
}

Index Emitter::totalCount() const {
    return s_.kind == EmitterKind::Nozzle ? Index(lattice_.size()) * layers_
                                          : Index(lattice_.size());
}

void Emitter::emit(Real t0, Real t1, Vec3Array& x, Vec3Array& v) const {
    if (s_.kind != EmitterKind::Nozzle) {
        if (t0 < 0)
            for (const Vec3& p : lattice_) x.push_back(p), v.push_back(s_.velocity);
        return;
    }
    for (int k = 0; k < layers_; ++k) {
        const Real tk = s_.from + k * layer_period_;
        const bool due = (t0 < 0) ? tk <= std::max<Real>(t1, 0) : (tk > t0 && tk <= t1);
        if (!due) continue;
        // Born at tk, it has travelled since then.
        const Vec3 base = s_.center + s_.direction * (s_.speed * std::max<Real>(t1 - tk, 0));
        for (const Vec3& o : lattice_) x.push_back(base + o), v.push_back(s_.speed * s_.direction);
    }
}

Vec3Array Emitter::birthPositions() const {
    if (s_.kind != EmitterKind::Nozzle) return lattice_;
    Vec3Array out;
    for (const Vec3& o : lattice_) out.push_back(s_.center + o);
    return out;
}

}  // namespace tomato::fluid
