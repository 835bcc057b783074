#include "legd/qp/problem.hpp"

namespace legd::qp {

Problem::Problem(Dimensions dims)
    : H(Eigen::MatrixXd::Zero(dims.n, dims.n)),
      g(Eigen::VectorXd::Zero(dims.n)),
      A_eq(RowMajorMatrix::Zero(dims.n_eq, dims.n)),
      b_eq(Eigen::VectorXd::Zero(dims.n_eq)),
      A_in(RowMajorMatrix::Zero(dims.n_in, dims.n)),
      lb_in(Eigen::VectorXd::Constant(dims.n_in, -kInf)),
      ub_in(Eigen::VectorXd::Constant(dims.n_in, kInf)),
      lb(Eigen::VectorXd::Constant(dims.n, -kInf)),
      ub(Eigen::VectorXd::Constant(dims.n, kInf)) {}

std::string_view to_string(Status status) {
  switch (status) {
    case Status::kOptimal: return "optimal";
    case Status::kInfeasible: return "infeasible";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kNotConvex: return "not_convex";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

}  // namespace legd::qp
