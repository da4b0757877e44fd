#pragma once
// Aggregation multigrid V-cycle as the preconditioner of conjugate gradient, for the
// implicit integrators' system A dv = b (thesis eq. 4.11) on stiff, light cloths, where
// Jacobi-CG needs ~1500 iterations (A = M - h^2 K with h^2 k / m ~ 1e6: CG's count follows
// sqrt(cond A), and cond A grows like N^2 on an N x N sheet once h^2 K dominates M).
//
// Hierarchy (built once from the cloth's topology, valid for grids and meshes alike):
// vertices are grouped by two rounds of heavy-edge matching on the structural-spring graph
// (edge weight: number of fine structural springs between two groups), giving aggregates
// of up to 4 vertices (2 x 2 squares on a grid), level after level until at most
// kCoarseVertices remain. Prolongation P is piecewise constant per aggregate, one 3 x 3
// identity per vertex (unsmoothed aggregation). The coarse operators are Galerkin,
// A_c = P^T A P: with this P every coarse 3 x 3 block is the sum of fine blocks, so the
// numeric product is one block addition per fine block through a map fixed at setup
// (no sparse matrix product per step).
//
// Per solve (every step: the matrix changes as the cloth moves): A (symmetric, as
// JacobianAssembly builds it) is copied into a 3 x 3 block-row (BSR) form, the coarse operators are
// summed, the diagonal blocks inverted, and the coarsest level factored by a sparse Cholesky whose
// symbolic analysis is kept. V-cycle: one forward block Gauss-Seidel sweep before, one backward
// sweep after the coarse correction: a symmetric positive definite preconditioner, as CG requires.
// Deterministic (sequential sweeps), so the result does not depend on the thread count.
#include <memory>
#include <vector>

#include "cloth/force_model.h"
#include "cloth/jacobian_assembly.h"

namespace tomato::cloth {

class AggregationMultigrid {
  public:
    static constexpr Index kCoarseVertices = 1200;
    static constexpr Real kOmega = 0.8;  // block-Jacobi damping, unless the spectrum needs less

    // Topology from the structural springs of `forces` (all edges of a mesh cloth); the
    // pattern of the matrices later passed to update() is that of JacobianAssembly.
    explicit AggregationMultigrid(const ForceModel& forces);
    ~AggregationMultigrid();
    // Numeric setup for the matrix A (3n x 3n, the JacobianAssembly pattern, both
    // triangles stored). Returns false when the coarsest factorisation fails.
    bool update(const SparseMatrix& A);
    // z = V-cycle(r): z ~ A^-1 r.
    void apply(const VectorX& r, VectorX& z);
    // y = A x with the block form of the last update().
    void multiply(const VectorX& x, VectorX& y) const;
    int levels() const { return int(levels_.size()); }
    Index levelVertices(int l) const { return levels_[l].n; }

  private:
    struct Level {
        Index n = 0;                        // vertices (3 DOFs each)
        std::vector<Index> row_begin, col;  // block rows: blocks row_begin[i] .. row_begin[i+1]
        std::vector<Index> diag;            // index of the diagonal block of each row
        std::vector<Real> val;              // 9 values per block, row-major
        std::vector<float> valf;            // the same in single precision (V-cycle products)
        std::vector<Real> diag_inv;         // 9 per vertex: inverse of the diagonal block
        std::vector<Index> aggregate;       // vertex -> coarse vertex (all but the coarsest)
        std::vector<Index> coarse_block;    // block -> block of the next level it adds into
        VectorX x, b, r;                    // V-cycle work vectors
        Real omega = 0;                     // Jacobi damping (estimateDamping)
    };
    void multiply(const Level& L, const Real* x, Real* y) const;
    void multiplyF(const Level& L, const Real* x, Real* y) const;
    void smooth(Level& L, bool from_zero);
    void cycle(int l);
    void estimateDamping(Level& L);

    std::vector<Level> levels_;
    struct Coarse;
    std::unique_ptr<Coarse> coarse_;  // the coarsest level's sparse Cholesky
    bool damping_set_ = false;
};

}  // namespace tomato::cloth
