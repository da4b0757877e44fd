#include "cloth/stability.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "cloth/cloth.h"
#include "cloth/jacobian_assembly.h"
#include "cloth/velocity_filter.h"
#include "core/error.h"

namespace tomato::cloth {

namespace {

constexpr Real kInfinity = std::numeric_limits<Real>::infinity();

bool anyFree(const ForceModel& f) {
    for (Index i = 0; i < f.vertexCount(); ++i)
        if (!f.isPinned(i)) return true;
    return false;
}

}  // namespace

Real largestEigenvalue(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                       const PowerMethodOptions& options) {
    return filteredSpectrum(forces, x, filter_lambda, options).k0;
}

FilteredSpectrum filteredSpectrum(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                                  const PowerMethodOptions& options) {
    if (!anyFree(forces) || forces.springs().empty()) return {};
    const Index n = forces.vertexCount();
    JacobianAssembly assembly(forces);
    // K = -df/dx (definite). Pinned rows/columns are cut; M^-1 is zero there.
    const Vec3Array v0(n, Vec3::Zero());
    assembly.fill(x, v0, 0, 0, -1, JacobianMode::Definite, true);
    const SparseMatrix& K = assembly.matrix();
    std::unique_ptr<VelocityFilter> filter;
    if (filter_lambda > 0) filter = std::make_unique<VelocityFilter>(forces, filter_lambda);
    const auto& inv_m = forces.inverseMasses();
    const auto& m = forces.masses();

    // Algorithm 2, line 1: a random start vector (fixed seed: reproducible).
    std::mt19937 rng(12345);
    std::uniform_real_distribution<Real> uni(-1, 1);
    VectorX v(3 * n), y(3 * n);
    for (Index i = 0; i < 3 * n; ++i) v[i] = inv_m[i / 3] > 0 ? uni(rng) : 0;
    Vec3Array as_vec3(n);
    Real estimate = 0, previous = -1, factor = 1;
    for (int it = 0; it < options.max_iterations; ++it) {
        y.noalias() = K * v;  // line 3: v <- A v, with A = M^-1 K
        Real quotient_num = v.dot(y), quotient_den = 0;
        for (Index i = 0; i < 3 * n; ++i) {
            quotient_den += m[i / 3] * v[i] * v[i] * (inv_m[i / 3] > 0 ? 1 : 0);
            y[i] *= inv_m[i / 3];
        }
        const Real alpha = y.cwiseAbs().maxCoeff();  // line 4
        if (!(alpha > 0)) return {};
        // Without the filter the Rayleigh quotient v.Kv / v.Mv (M^-1 K is symmetric in the
        // M inner product) is the sharper estimate; with it, Algorithm 2's alpha.
        estimate = filter ? alpha : quotient_num / quotient_den;
        v = y / alpha;  // line 5
        if (filter) {   // line 6
            for (Index i = 0; i < n; ++i) as_vec3[i] = v.segment<3>(3 * i);
            filter->apply(as_vec3);
            Real num = 0, den = 0;  // the filter's factor on this mode, M inner product
            for (Index i = 0; i < n; ++i) {
                const Vec3 u = v.segment<3>(3 * i);
                num += m[i] * u.dot(as_vec3[i]);
                den += m[i] * u.squaredNorm();
                v.segment<3>(3 * i) = as_vec3[i];
            }
            if (den > 0) factor = std::clamp<Real>(num / den, 1e-12, 1);
        }
        if (it > 10 && std::abs(estimate - previous) <= options.tolerance * estimate) break;
        previous = estimate;
    }
    return {estimate, filter ? factor : 1};
}

Real denseLargestEigenvalue(const ForceModel& forces, const Vec3Array& x) {
    const Index n = forces.vertexCount();
    if (n > 2000) throw InputError("dense eigen solve is for small meshes (<= 2000 vertices)");
    if (!anyFree(forces) || forces.springs().empty()) return 0;
    JacobianAssembly assembly(forces);
    assembly.fill(x, Vec3Array(n, Vec3::Zero()), 0, 0, -1, JacobianMode::Definite, true);
    Eigen::MatrixXd K = Eigen::MatrixXd(assembly.matrix());
    std::vector<Index> free;
    for (Index i = 0; i < 3 * n; ++i)
        if (!forces.isPinned(i / 3)) free.push_back(i);
    const Index nf = static_cast<Index>(free.size());
    Eigen::MatrixXd S(nf, nf);
    for (Index a = 0; a < nf; ++a)
        for (Index b = 0; b < nf; ++b)
            S(a, b) = K(free[a], free[b]) / std::sqrt(forces.masses()[free[a] / 3] * forces.masses()[free[b] / 3]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
    return es.eigenvalues().maxCoeff();
}

Real predictedMaxDt(IntegratorKind kind, Real k0, Real g) {
    if (isImplicit(kind) || !(k0 > 0)) return kInfinity;
    if (kind == IntegratorKind::RK4) return 2 * std::sqrt(2.0) / std::sqrt(k0);
    if (kind == IntegratorKind::SymplecticEuler && g < 1) return std::sqrt(2 * (1 + g) / k0);
    return 2 / std::sqrt(k0);  // eq. 4.18
}

bool boxermanStable(Real dt, Real k0, Real damping_per_mass) {
    return dt * (dt * k0 + 2 * damping_per_mass) <= 0.5;  // eq. 4.6 divided through by m
}

Real boxermanMaxDt(Real k0, Real c) {
    // Positive root of k0 dt^2 + 2 c dt - 0.5 = 0.
    if (k0 <= 0) return c > 0 ? 0.25 / c : kInfinity;
    return (-2 * c + std::sqrt(4 * c * c + 2 * k0)) / (2 * k0);
}

namespace {

bool trialStable(const ClothMesh& mesh, const Material& material, const std::vector<Index>& pinned,
                 IntegratorSettings settings, Real dt, const EmpiricalOptions& o) {
    settings.dt = dt;
    Cloth cloth(mesh, material, pinned, settings);
    // Perturb the free vertices from rest so every mode carries some energy.
    Real mean_rest = 0;
    for (const Spring& s : cloth.springs()) mean_rest += s.rest;
    mean_rest /= std::max<std::size_t>(cloth.springs().size(), 1);
    auto st = cloth.saveState();
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<Real> uni(-1, 1);
    std::vector<char> is_pinned(cloth.vertexCount(), 0);
    for (Index p : pinned) is_pinned[p] = 1;
    for (Index i = 0; i < cloth.vertexCount(); ++i)
        if (!is_pinned[i]) st.x[i] += o.perturbation * mean_rest * Vec3(uni(rng), uni(rng), uni(rng));
    cloth.restoreState(st);
    const Vec3 g = Vec3::Zero();
    const Real e0 = cloth.kineticEnergy() + cloth.potentialEnergy(g);
    for (int k = 0; k < o.steps; ++k)
        if (!cloth.step(dt, g)) return false;
    const Real e1 = cloth.kineticEnergy() + cloth.potentialEnergy(g);
    return std::isfinite(e1) && e1 <= 10 * e0;
}

}  // namespace

Real empiricalMaxDt(const ClothMesh& mesh, const Material& material, const std::vector<Index>& pinned,
                    const IntegratorSettings& settings, const EmpiricalOptions& o) {
    Real lo = o.dt_low, hi = o.dt_high;
    if (lo <= 0 || hi <= 0) {
        Cloth probe(mesh, material, pinned, settings);
        Real guess = predictedMaxDt(settings.kind, probe.k0());
        if (!std::isfinite(guess)) guess = 1.0;
        if (lo <= 0) lo = guess / 8;
        if (hi <= 0) hi = guess * 8;
    }
    // Grow/shrink the bracket until lo is stable and hi unstable.
    for (int k = 0; k < 20 && !trialStable(mesh, material, pinned, settings, lo, o); ++k) hi = lo, lo /= 4;
    for (int k = 0; k < 20 && trialStable(mesh, material, pinned, settings, hi, o); ++k) lo = hi, hi *= 4;
    while (hi - lo > o.relative_tolerance * lo) {
        const Real mid = 0.5 * (lo + hi);
        (trialStable(mesh, material, pinned, settings, mid, o) ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace tomato::cloth
