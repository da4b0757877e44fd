#include "cloth/jacobian_assembly.h"

#include <algorithm>

#include "cloth/damping_force.h"
#include "cloth/parallel.h"
#include "cloth/spring_force.h"

namespace tomato::cloth {

JacobianAssembly::JacobianAssembly(const ForceModel& forces) : forces_(forces) {
    const Index n = forces.vertexCount();
    const auto& springs = forces.springs();
    // Block-column structure: vertex J's column holds J itself and every spring neighbour.
    std::vector<std::vector<Index>> rows(n);
    for (Index i = 0; i < n; ++i) rows[i].push_back(i);
    for (const Spring& s : springs) rows[s.i].push_back(s.j), rows[s.j].push_back(s.i);
    for (auto& r : rows) {
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
    }
    std::size_t nnz = 0;
    for (const auto& r : rows) nnz += 9 * r.size();
    matrix_.resize(3 * n, 3 * n);
    matrix_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
    int* outer = matrix_.outerIndexPtr();
    int* inner = matrix_.innerIndexPtr();
    int pos = 0;
    diag_base_.resize(n), col_stride_.resize(n);
    for (Index J = 0; J < n; ++J) {
        const int stride = 3 * int(rows[J].size());
        col_stride_[J] = stride;
        for (int c = 0; c < 3; ++c) {
            outer[3 * J + c] = pos;
            for (Index I : rows[J])
                for (int r = 0; r < 3; ++r) inner[pos++] = 3 * I + r;
        }
    }
    outer[3 * n] = pos;
    std::fill(matrix_.valuePtr(), matrix_.valuePtr() + nnz, 0.0);
    const auto base = [&](Index I, Index J) {
        const auto& r = rows[J];
        const int p = int(std::lower_bound(r.begin(), r.end(), I) - r.begin());
        return outer[3 * J] + 3 * p;
    };
    for (Index i = 0; i < n; ++i) diag_base_[i] = base(i, i);
    ij_base_.resize(springs.size()), ji_base_.resize(springs.size());
    for (std::size_t s = 0; s < springs.size(); ++s) {
        ij_base_[s] = base(springs[s].i, springs[s].j);
        ji_base_[s] = base(springs[s].j, springs[s].i);
    }
    spring_block_.resize(springs.size());
    position_block_.resize(springs.size());
}

void JacobianAssembly::setBlock(int base, int stride, const Mat3& m) {
    Real* v = matrix_.valuePtr();
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) v[base + c * stride + r] = m(r, c);
}

void JacobianAssembly::addBlock(int base, int stride, const Mat3& m) {
    Real* v = matrix_.valuePtr();
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) v[base + c * stride + r] += m(r, c);
}

void JacobianAssembly::fill(const Vec3Array& x, const Vec3Array& v, Real a, Real b, Real c,
                            JacobianMode mode, bool eliminate_pinned, bool exact_product) {
    const auto& springs = forces_.springs();
    const Material& mat = forces_.material();
    const DampingModel dm = mat.damping_model;
    const bool definite = mode == JacobianMode::Definite;
    const Index ns = static_cast<Index>(springs.size());
    const Index n = forces_.vertexCount();
    const auto pinned = [&](Index i) { return eliminate_pinned && forces_.isPinned(i); };
#pragma omp parallel if (n >= kParallelMinimum)
    {
        // Off-diagonal blocks: each spring owns its (i,j) and (j,i) blocks (pairs are unique).
#pragma omp for schedule(static)
        for (Index s = 0; s < ns; ++s) {
            const Spring& sp = springs[s];
            const Vec3 &xi = x[sp.i], &xj = x[sp.j];
            Mat3 K = springJacobian(xi, xj, sp.stiffness, sp.rest, definite);
            if (!definite) K += dampingPositionJacobian(dm, mat.damping, xi, xj, v[sp.i], v[sp.j]);
            position_block_[s] = K;
            if (definite && exact_product)
                position_block_[s] =
                    springJacobian(xi, xj, sp.stiffness, sp.rest, false) +
                    dampingPositionJacobian(dm, mat.damping, xi, xj, v[sp.i], v[sp.j]);
            Mat3 B = c * K;
            if (b != 0) B += b * dampingVelocityJacobian(dm, mat.damping, xi, xj);
            spring_block_[s] = B;
            const bool cut = pinned(sp.i) || pinned(sp.j);
            // df_i/dx_j = B and df_j/dx_i = B too (f_j = -f_i, and it depends on x_j - x_i).
            setBlock(ij_base_[s], col_stride_[sp.j], cut ? Mat3::Zero() : B);
            setBlock(ji_base_[s], col_stride_[sp.i], cut ? Mat3::Zero() : B);
        }
        // Diagonal blocks, gathered in spring order (deterministic for any thread count).
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            if (pinned(i)) {
                setBlock(diag_base_[i], col_stride_[i], Mat3::Identity());
                continue;
            }
            Real diag = a * forces_.masses()[i];
            if (dm == DampingModel::Point) diag -= b * mat.damping;
            diag -= b * mat.air_friction;
            Mat3 D = diag * Mat3::Identity();
            for (Index e = forces_.incidentBegin(i); e < forces_.incidentBegin(i + 1); ++e)
                D -= spring_block_[forces_.incidentEntry(e) >> 1];
            setBlock(diag_base_[i], col_stride_[i], D);
        }
    }
    for (const DragForce& d : forces_.drags())
        if (!pinned(d.vertex))
            addBlock(diag_base_[d.vertex], col_stride_[d.vertex],
                     -c * d.stiffness * Mat3::Identity());
}

void JacobianAssembly::applyPositionJacobian(const Vec3Array& w, Vec3Array& out) const {
    const auto& springs = forces_.springs();
    const Index n = forces_.vertexCount();
    out.resize(n);
    // Gathered per vertex in spring order: deterministic for any thread count.
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
    for (Index i = 0; i < n; ++i) {
        Vec3 r = Vec3::Zero();
        for (Index e = forces_.incidentBegin(i); e < forces_.incidentBegin(i + 1); ++e) {
            const Index code = forces_.incidentEntry(e), s = code >> 1;
            const Index other = (code & 1) ? springs[s].i : springs[s].j;
            r += position_block_[s] * (w[other] - w[i]);
        }
        out[i] = r;
    }
    for (const DragForce& d : forces_.drags()) out[d.vertex] -= d.stiffness * w[d.vertex];
}

}  // namespace tomato::cloth
