#include "cloth/multigrid.h"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace tomato::cloth {

namespace {

using Graph = std::vector<std::vector<std::pair<Index, Real>>>;  // neighbour, weight

// Heavy-edge matching: each unmatched vertex, in order, pairs with its unmatched neighbour
// of largest weight (ties: the first listed). Returns vertex -> group and the group count.
Index match(const Graph& g, std::vector<Index>& group) {
    const Index n = Index(g.size());
    group.assign(n, -1);
    Index count = 0;
    for (Index i = 0; i < n; ++i) {
        if (group[i] >= 0) continue;
        Index best = -1;
        Real best_w = 0;
        for (const auto& [j, w] : g[i])
            if (group[j] < 0 && j != i && w > best_w) best = j, best_w = w;
        group[i] = count;
        if (best >= 0) group[best] = count;
        ++count;
    }
    return count;
}

Graph contract(const Graph& g, const std::vector<Index>& group, Index groups) {
    std::vector<std::map<Index, Real>> acc(groups);
    for (Index i = 0; i < Index(g.size()); ++i)
        for (const auto& [j, w] : g[i])
            if (group[i] != group[j]) acc[group[i]][group[j]] += w;
    Graph out(groups);
    for (Index a = 0; a < groups; ++a) out[a].assign(acc[a].begin(), acc[a].end());
    return out;
}

using Block = Eigen::Matrix<Real, 3, 3, Eigen::RowMajor>;
using BlockMap = Eigen::Map<Block>;
using ConstBlockMap = Eigen::Map<const Block>;

}  // namespace

struct AggregationMultigrid::Coarse {
    SparseMatrix matrix;
    std::vector<int> offset;  // per coarse block: 3 offsets (one per column) into matrix values
    Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
    bool analysed = false;
    VectorX x;
};

AggregationMultigrid::AggregationMultigrid(const ForceModel& forces) {
    const Index n = forces.vertexCount();
    Graph g(n);
    for (const Spring& s : forces.springs())
        if (s.kind == SpringKind::Structural)
            g[s.i].push_back({s.j, 1}), g[s.j].push_back({s.i, 1});
    levels_.emplace_back();
    levels_.back().n = n;
    while (levels_.back().n > kCoarseVertices) {
        // Two matching rounds: aggregates of up to four vertices.
        std::vector<Index> g1, g2;
        const Index n1 = match(g, g1);
        Graph c1 = contract(g, g1, n1);
        const Index n2 = match(c1, g2);
        if (n2 > levels_.back().n * 3 / 4) break;  // the graph does not coarsen (few edges)
        Level& fine = levels_.back();
        fine.aggregate.resize(fine.n);
        for (Index i = 0; i < fine.n; ++i) fine.aggregate[i] = g2[g1[i]];
        g = contract(c1, g2, n2);
        Level next;
        next.n = n2;
        levels_.push_back(std::move(next));
    }
    coarse_ = std::make_unique<Coarse>();
}

AggregationMultigrid::~AggregationMultigrid() = default;

bool AggregationMultigrid::update(const SparseMatrix& A) {
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const Real* values = A.valuePtr();
    Level& fine = levels_[0];
    if (fine.col.empty()) {
        // First call: the block patterns of every level and the maps (then fixed).
        fine.row_begin.assign(fine.n + 1, 0);
        for (Index R = 0; R < fine.n; ++R) {
            for (int p = outer[3 * R]; p < outer[3 * R + 1]; p += 3)
                fine.col.push_back(inner[p] / 3);
            fine.row_begin[R + 1] = Index(fine.col.size());
        }
        for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
            Level& L = levels_[l];
            Level& N = levels_[l + 1];
            std::vector<std::vector<Index>> cols(N.n);
            for (Index R = 0; R < L.n; ++R)
                for (Index k = L.row_begin[R]; k < L.row_begin[R + 1]; ++k)
                    cols[L.aggregate[R]].push_back(L.aggregate[L.col[k]]);
            N.row_begin.assign(N.n + 1, 0);
            for (Index I = 0; I < N.n; ++I) {
                auto& c = cols[I];
                std::sort(c.begin(), c.end());
                c.erase(std::unique(c.begin(), c.end()), c.end());
                N.col.insert(N.col.end(), c.begin(), c.end());
                N.row_begin[I + 1] = Index(N.col.size());
            }
            L.coarse_block.resize(L.col.size());
            for (Index R = 0; R < L.n; ++R) {
                const Index I = L.aggregate[R];
                const auto b = N.col.begin() + N.row_begin[I],
                           e = N.col.begin() + N.row_begin[I + 1];
                for (Index k = L.row_begin[R]; k < L.row_begin[R + 1]; ++k)
                    L.coarse_block[k] =
                        Index(std::lower_bound(b, e, L.aggregate[L.col[k]]) - N.col.begin());
            }
        }
        for (Level& L : levels_) {
            L.diag.resize(L.n);
            for (Index R = 0; R < L.n; ++R)
                L.diag[R] = Index(std::find(L.col.begin() + L.row_begin[R],
                                            L.col.begin() + L.row_begin[R + 1], R) -
                                  L.col.begin());
            L.val.assign(9 * L.col.size(), 0);
            L.valf.assign(9 * L.col.size(), 0);
            L.diag_inv.assign(9 * L.n, 0);
            L.x.setZero(3 * L.n), L.b.setZero(3 * L.n), L.r.setZero(3 * L.n);
        }
        // The coarsest level as a scalar sparse matrix (full pattern) for CHOLMOD.
        Level& C = levels_.back();
        Coarse& co = *coarse_;
        std::vector<Eigen::Triplet<Real, int>> t;
        for (Index R = 0; R < C.n; ++R)
            for (Index k = C.row_begin[R]; k < C.row_begin[R + 1]; ++k)
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) t.emplace_back(3 * R + r, 3 * C.col[k] + c, 1.0);
        co.matrix.resize(3 * C.n, 3 * C.n);
        co.matrix.setFromTriplets(t.begin(), t.end());
        co.offset.resize(3 * C.col.size());
        const int* co_outer = co.matrix.outerIndexPtr();
        const int* co_inner = co.matrix.innerIndexPtr();
        for (Index R = 0; R < C.n; ++R)
            for (Index k = C.row_begin[R]; k < C.row_begin[R + 1]; ++k)
                for (int c = 0; c < 3; ++c) {
                    const int* b = co_inner + co_outer[3 * C.col[k] + c];
                    const int* e = co_inner + co_outer[3 * C.col[k] + c + 1];
                    co.offset[3 * k + c] = int(std::lower_bound(b, e, 3 * R) - co_inner);
                }
        co.x.setZero(3 * C.n);
    }
    // Numeric: fine blocks from A, then Galerkin sums level by level. A is symmetric (as
    // JacobianAssembly builds it, bitwise), so block row R is read from A's own columns
    // 3R .. 3R + 2, which hold the blocks of row R in order: one sequential stream.
    for (Index R = 0; R < fine.n; ++R) {
        const Index first = fine.row_begin[R], count = fine.row_begin[R + 1] - first;
        for (int r = 0; r < 3; ++r) {
            const Real* src = values + outer[3 * R + r];
            Real* dst = fine.val.data() + 9 * std::size_t(first) + 3 * r;
            for (Index p = 0; p < count; ++p, src += 3, dst += 9)
                dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
        }
    }
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        const Level& L = levels_[l];
        Level& N = levels_[l + 1];
        std::fill(N.val.begin(), N.val.end(), 0.0);
        for (std::size_t k = 0; k < L.col.size(); ++k) {
            const Real* src = L.val.data() + 9 * k;
            Real* dst = N.val.data() + 9 * std::size_t(L.coarse_block[k]);
            for (int q = 0; q < 9; ++q) dst[q] += src[q];
        }
    }
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        Level& L = levels_[l];
        for (Index R = 0; R < L.n; ++R) {
            const Block D = ConstBlockMap(L.val.data() + 9 * std::size_t(L.diag[R]));
            BlockMap(L.diag_inv.data() + 9 * std::size_t(R)) = D.inverse();
        }
    }
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        Level& L = levels_[l];
        for (std::size_t q = 0; q < L.val.size(); ++q) L.valf[q] = float(L.val[q]);
    }
    if (!damping_set_) {
        for (std::size_t l = 0; l + 1 < levels_.size(); ++l) estimateDamping(levels_[l]);
        damping_set_ = true;
    }
    Level& C = levels_.back();
    Coarse& co = *coarse_;
    Real* cv = co.matrix.valuePtr();
    for (std::size_t k = 0; k < C.col.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            const Real* src = C.val.data() + 9 * k + c;
            Real* dst = cv + co.offset[3 * k + c];
            dst[0] = src[0], dst[1] = src[3], dst[2] = src[6];
        }
    if (!co.analysed) {
        co.llt.analyzePattern(co.matrix);
        co.analysed = true;
    }
    co.llt.factorize(co.matrix);
    return co.llt.info() == Eigen::Success;
}

void AggregationMultigrid::multiply(const Level& L, const Real* x, Real* y) const {
    for (Index R = 0; R < L.n; ++R) {
        Vec3 s0 = Vec3::Zero(), s1 = Vec3::Zero();  // two chains: half the add latency
        Index k = L.row_begin[R];
        const Index end = L.row_begin[R + 1];
        for (; k + 1 < end; k += 2) {
            s0.noalias() += ConstBlockMap(L.val.data() + 9 * std::size_t(k)) *
                            Eigen::Map<const Vec3>(x + 3 * L.col[k]);
            s1.noalias() += ConstBlockMap(L.val.data() + 9 * std::size_t(k + 1)) *
                            Eigen::Map<const Vec3>(x + 3 * L.col[k + 1]);
        }
        if (k < end)
            s0.noalias() += ConstBlockMap(L.val.data() + 9 * std::size_t(k)) *
                            Eigen::Map<const Vec3>(x + 3 * L.col[k]);
        Eigen::Map<Vec3>(y + 3 * R) = s0 + s1;
    }
}

void AggregationMultigrid::multiplyF(const Level& L, const Real* x, Real* y) const {
    // The V-cycle's products: the same sums with the single-precision copy of the blocks
    // (the fine matrix is ~30 MB in double: the product is bound by memory traffic).
    using BlockF = Eigen::Matrix<float, 3, 3, Eigen::RowMajor>;
    const float* val = L.valf.data();
    for (Index R = 0; R < L.n; ++R) {
        Vec3 s0 = Vec3::Zero(), s1 = Vec3::Zero();
        Index k = L.row_begin[R];
        const Index end = L.row_begin[R + 1];
        for (; k + 1 < end; k += 2) {
            s0.noalias() += Eigen::Map<const BlockF>(val + 9 * std::size_t(k)).cast<Real>() *
                            Eigen::Map<const Vec3>(x + 3 * L.col[k]);
            s1.noalias() += Eigen::Map<const BlockF>(val + 9 * std::size_t(k + 1)).cast<Real>() *
                            Eigen::Map<const Vec3>(x + 3 * L.col[k + 1]);
        }
        if (k < end)
            s0.noalias() += Eigen::Map<const BlockF>(val + 9 * std::size_t(k)).cast<Real>() *
                            Eigen::Map<const Vec3>(x + 3 * L.col[k]);
        Eigen::Map<Vec3>(y + 3 * R) = s0 + s1;
    }
}

void AggregationMultigrid::multiply(const VectorX& x, VectorX& y) const {
    y.resize(x.size());
    multiply(levels_[0], x.data(), y.data());
}

void AggregationMultigrid::smooth(Level& L, bool from_zero) {
    // Damped block Jacobi, x <- x + omega D^-1 (b - A x); from x = 0 that is omega D^-1 b
    // (no product). The same sweep before and after the coarse correction keeps the cycle
    // symmetric. (Block Gauss-Seidel measured 2.5x the cost of a product per sweep here, its
    // rows wait for each other, for 26 -> 25 CG iterations: Jacobi is cheaper per solve.)
    const Real* dinv = L.diag_inv.data();
    if (from_zero) {
        for (Index R = 0; R < L.n; ++R)
            L.x.segment<3>(3 * R) =
                L.omega * (ConstBlockMap(dinv + 9 * std::size_t(R)) * L.b.segment<3>(3 * R));
        return;
    }
    multiplyF(L, L.x.data(), L.r.data());
    for (Index R = 0; R < L.n; ++R)
        L.x.segment<3>(3 * R) += L.omega * (ConstBlockMap(dinv + 9 * std::size_t(R)) *
                                            (L.b.segment<3>(3 * R) - L.r.segment<3>(3 * R)));
}

void AggregationMultigrid::cycle(int l) {
    Level& L = levels_[l];
    if (l + 1 == int(levels_.size())) {
        coarse_->x = coarse_->llt.solve(L.b);
        L.x = coarse_->x;
        return;
    }
    smooth(L, true);
    multiplyF(L, L.x.data(), L.r.data());
    L.r = L.b - L.r;
    Level& N = levels_[l + 1];
    N.b.setZero();
    for (Index R = 0; R < L.n; ++R)
        N.b.segment<3>(3 * L.aggregate[R]) += L.r.segment<3>(3 * R);  // P^T r
    cycle(l + 1);
    for (Index R = 0; R < L.n; ++R)
        L.x.segment<3>(3 * R) += N.x.segment<3>(3 * L.aggregate[R]);  // + P e
    smooth(L, false);
}

void AggregationMultigrid::estimateDamping(Level& L) {
    // omega = min(kOmega, 1.5 / lambda_max(D^-1 A)): the smoother must contract every mode
    // (omega lambda < 2) for the cycle to stay positive definite. Power iteration from a
    // fixed start, 15 products, at the first update only (the spectrum of D^-1 A depends
    // on the topology and the stiffness ratios, not much on the pose).
    VectorX q = VectorX::Ones(3 * L.n), aq(3 * L.n);
    Real lambda = 0;
    for (int it = 0; it < 15; ++it) {
        multiply(L, q.data(), aq.data());
        for (Index R = 0; R < L.n; ++R)
            q.segment<3>(3 * R) =
                ConstBlockMap(L.diag_inv.data() + 9 * std::size_t(R)) * aq.segment<3>(3 * R);
        lambda = q.norm() / std::sqrt(Real(3 * L.n));  // |D^-1 A q| with |q| = sqrt(3n)
        if (!(lambda > 0) || !std::isfinite(lambda)) break;
        q *= std::sqrt(Real(3 * L.n)) / q.norm();
    }
    L.omega = (lambda > 0 && std::isfinite(lambda)) ? std::min(kOmega, 1.5 / lambda) : kOmega;
}

void AggregationMultigrid::apply(const VectorX& r, VectorX& z) {
    levels_[0].b = r;
    cycle(0);
    z = levels_[0].x;
}

}  // namespace tomato::cloth
