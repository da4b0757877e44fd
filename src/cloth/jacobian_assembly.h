#pragma once
// Force Jacobians df/dx and df/dv of a ForceModel as one Eigen sparse matrix (3n x 3n),
// in the combination the implicit integrators need (thesis eqs. 4.10-4.11, Baraff-Witkin):
//   J = a M + b df/dv + c df/dx
// e.g. a = 1, b = -h, c = -h^2 gives the backward-Euler system matrix; (0, 0, 1) gives
// df/dx alone. The sparsity pattern (3x3 blocks: the diagonal and one block per spring
// end pair) is built once in the constructor; fill() only rewrites the values, so a sparse
// Cholesky's symbolic analysis stays valid between steps.
//
// Pinned vertices (constraint filtering, Baraff-Witkin's S = 0 for a fully pinned vertex):
// with eliminate_pinned their rows and columns become identity and the right-hand side
// rows are zeroed by the caller, which is exactly the CG of the filtered system on the
// free DOFs (and, for Cholesky, the elimination of the pinned DOFs); explicit zeros keep
// the pattern unchanged.
#include <Eigen/SparseCore>
#include <vector>

#include "cloth/force_model.h"

namespace tomato::cloth {

using SparseMatrix = Eigen::SparseMatrix<Real, Eigen::ColMajor, int>;
using VectorX = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

enum class JacobianMode {
    Exact,     // the true derivatives (compressed springs, projected-damping position term)
    Definite,  // symmetric, for the solvers: compressed springs clamped, no damping dx term
};

class JacobianAssembly {
  public:
    explicit JacobianAssembly(const ForceModel& forces);
    // exact_product: applyPositionJacobian() uses the Exact derivatives even when the
    // matrix is Definite. A one-solve (linearised) step then errs only through the
    // matrix, by O(h^2 dv) = O(h^3) per step, instead of O(h^2) through the right-hand
    // side, which is what keeps BDF2 second order on compressed, damped cloth.
    void fill(const Vec3Array& x, const Vec3Array& v, Real a, Real b, Real c, JacobianMode mode,
              bool eliminate_pinned, bool exact_product = false);
    const SparseMatrix& matrix() const { return matrix_; }
    // out = (df/dx) w with the position Jacobian of the last fill() (its mode, or Exact
    // with exact_product), computed spring by spring without a second matrix; pinned rows
    // are not treated specially.
    void applyPositionJacobian(const Vec3Array& w, Vec3Array& out) const;

  private:
    // Values of the 3x3 block whose top-left entry is at `base`, column stride `stride`.
    void setBlock(int base, int stride, const Mat3& m);
    void addBlock(int base, int stride, const Mat3& m);

    const ForceModel& forces_;
    SparseMatrix matrix_;
    std::vector<int> diag_base_, col_stride_;  // per vertex
    std::vector<int> ij_base_, ji_base_;       // per spring: block (i,j) and block (j,i)
    std::vector<Mat3> spring_block_;           // scratch: b*dfi/dvj + c*dfi/dxj per spring
    std::vector<Mat3> position_block_;         // dfi/dxj per spring, of the last fill
};

}  // namespace tomato::cloth
