#pragma once
// Where a fluid's particles come from (thesis 9.1; fig. 7.8 pours liquid from a nozzle):
// a block or a sphere filled on a cubic lattice at t = 0, or a nozzle that pours discs
// of particles at its exit speed over [from, to].
#include <string>
#include <vector>

#include "fluid/fluid_settings.h"

namespace tomato::fluid {

class Emitter {
  public:
    // Throws InputError (naming the fluid and the emitter) when the settings are
    // invalid or the emitter would produce no particle.
    Emitter(const EmitterSettings& s, const std::string& fluid_name, int index);

    // Appends the particles due in (t0, t1] (t0 < 0 means "the start", emitting the
    // block/sphere and nozzle discs due at t = 0) to x and v.
    void emit(Real t0, Real t1, Vec3Array& x, Vec3Array& v) const;
    // Every particle this emitter will ever create.
    Index totalCount() const;
    // All positions it will create, at their birth, for the start check.
    Vec3Array birthPositions() const;
    const std::string& label() const { return label_; }

  private:
    EmitterSettings s_;
    std::string label_;
    Vec3Array lattice_;  // block/sphere particles, or one nozzle disc (relative)
    Real layer_period_ = 0;
    int layers_ = 0;
};

}  // namespace tomato::fluid
