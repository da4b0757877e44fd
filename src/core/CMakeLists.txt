tomato_module(tomato_core DEPS Eigen3::Eigen OpenMP::OpenMP_CXX)
