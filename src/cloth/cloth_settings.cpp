#include "cloth/cloth_settings.h"

namespace tomato::cloth {

std::string_view toString(DampingModel m) {
    switch (m) {
        case DampingModel::None:
            return "none";
        case DampingModel::Spring:
            return "spring";
        case DampingModel::Point:
            return "point";
        case DampingModel::Projected:
            return "projected";
    }
    return "?";
}

std::string_view toString(IntegratorKind k) {
    switch (k) {
        case IntegratorKind::ForwardEuler:
            return "forward_euler";
        case IntegratorKind::SymplecticEuler:
            return "symplectic_euler";
        case IntegratorKind::Verlet:
            return "verlet";
        case IntegratorKind::RK4:
            return "rk4";
        case IntegratorKind::BackwardEuler:
            return "backward_euler";
        case IntegratorKind::BDF2:
            return "bdf2";
    }
    return "?";
}

std::string_view toString(LinearSolverKind s) {
    switch (s) {
        case LinearSolverKind::CG:
            return "cg";
        case LinearSolverKind::Cholmod:
            return "cholmod";
        case LinearSolverKind::Multigrid:
            return "multigrid";
    }
    return "?";
}

std::string_view toString(OnInstability o) {
    switch (o) {
        case OnInstability::Stop:
            return "stop";
        case OnInstability::HalveDt:
            return "halve_dt";
        case OnInstability::Implicit:
            return "implicit";
    }
    return "?";
}

std::string_view toString(FilterForm f) {
    switch (f) {
        case FilterForm::Consistent:
            return "consistent";
        case FilterForm::Thesis:
            return "thesis";
    }
    return "?";
}

bool isImplicit(IntegratorKind k) {
    return k == IntegratorKind::BackwardEuler || k == IntegratorKind::BDF2;
}

}  // namespace tomato::cloth
