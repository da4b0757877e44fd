#pragma once
// Shared numeric vocabulary of every module: the scalar type, small vectors and the
// flat (structure-of-arrays) containers that hold simulation state (docs/architecture.md,
// conventions: state as flat arrays of Eigen vectors).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstdint>
#include <vector>

namespace tomato {

using Real = double;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Vec3i = Eigen::Matrix<int, 3, 1>;
using Index = std::int32_t;

// A flat array of 3-vectors. Eigen's fixed-size Vec3 (24 bytes) needs no special
// alignment, so a plain std::vector is safe and contiguous.
using Vec3Array = std::vector<Vec3>;

}  // namespace tomato
