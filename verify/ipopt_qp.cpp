// Ipopt reference solution of the box QP; see ipopt_qp.h. The Ipopt headers stay in this file.
#include "walkrun/verify/ipopt_qp.h"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace walkrun {
namespace {

// Bounds beyond Ipopt's nlp_lower_bound_inf / nlp_upper_bound_inf (∓1e19) mean "no bound".
constexpr double kIpoptInfinity = 1e20;

// min ½ xᵀHx + gᵀx over the box as a TNLP: n variables, no constraints, the lower triangle of H as the Hessian.
class BoxQpTnlp final : public Ipopt::TNLP {
 public:
  BoxQpTnlp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper)
      : H_(H), g_(g), lower_(lower), upper_(upper), x_(Eigen::VectorXd::Zero(g.size())) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(g_.size());
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index, Ipopt::Number*,
                       Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = std::isinf(lower_(i)) ? -kIpoptInfinity : lower_(i);
      x_u[i] = std::isinf(upper_(i)) ? kIpoptInfinity : upper_(i);
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (init_z || init_lambda) return false;  // not requested with the default options
    if (init_x)
      for (Ipopt::Index i = 0; i < n; ++i) x[i] = std::clamp(0.0, lower_(i), upper_(i));
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    obj_value = 0.5 * xv.dot(H_.selfadjointView<Eigen::Lower>() * xv) + g_.dot(xv);
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = H_.selfadjointView<Eigen::Lower>() * xv + g_;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override { return true; }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index*,
                  Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }

  // ∇²L = σ_f H (no constraints), lower triangle row by row: (0,0), (1,0), (1,1), (2,0), …
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    Ipopt::Index e = 0;
    for (Ipopt::Index i = 0; i < n; ++i)
      for (Ipopt::Index j = 0; j <= i; ++j, ++e) {
        if (values == nullptr) {
          iRow[e] = i;
          jCol[e] = j;
        } else {
          values[e] = obj_factor * H_(i, j);
        }
      }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    objective_ = obj_value;
    finalized_ = true;
  }

  const Eigen::VectorXd& x() const { return x_; }
  double objective() const { return objective_; }
  bool finalized() const { return finalized_; }

 private:
  const Eigen::MatrixXd& H_;
  const Eigen::VectorXd& g_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  Eigen::VectorXd x_;
  double objective_ = 0.0;
  bool finalized_ = false;
};

std::string status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown status " + std::to_string(static_cast<int>(s));
}

void check_input(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                 const Eigen::VectorXd& upper, double tolerance) {
  const Eigen::Index n = g.size();
  if (H.rows() != n || H.cols() != n)
    throw std::invalid_argument("solve_box_qp_ipopt: expected H of " + std::to_string(n) + "×" +
                                std::to_string(n) + " (the size of g), got " + std::to_string(H.rows()) + "×" +
                                std::to_string(H.cols()));
  if (lower.size() != n || upper.size() != n)
    throw std::invalid_argument("solve_box_qp_ipopt: expected lower and upper of size " + std::to_string(n) +
                                ", got " + std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  if (!H.allFinite() || !g.allFinite())
    throw std::invalid_argument("solve_box_qp_ipopt: expected finite H and g, got a NaN or infinite entry");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lower(i) <= upper(i)))
      throw std::invalid_argument("solve_box_qp_ipopt: expected lower ≤ upper, got lower = " +
                                  std::to_string(lower(i)) + " > upper = " + std::to_string(upper(i)) +
                                  " at index " + std::to_string(i));
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw std::invalid_argument("solve_box_qp_ipopt: expected a finite tolerance > 0, got " +
                                std::to_string(tolerance));
}

}  // namespace

BoxQpReference solve_box_qp_ipopt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                  const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, double tolerance) {
  check_input(H, g, lower, upper, tolerance);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> options = app->Options();
  const bool ok = options->SetIntegerValue("print_level", 0) && options->SetStringValue("sb", "yes") &&
                  options->SetStringValue("mu_strategy", "adaptive") && options->SetNumericValue("tol", tolerance) &&
                  options->SetNumericValue("bound_relax_factor", 0.0) &&
                  options->SetStringValue("honor_original_bounds", "yes") &&
                  options->SetStringValue("hessian_constant", "yes");
  if (!ok) throw std::runtime_error("solve_box_qp_ipopt: expected Ipopt to accept its options, got a rejection");
  // Initialize(""): no options file (Initialize() would read ./ipopt.opt if one happened to exist).
  if (app->Initialize("") != Ipopt::Solve_Succeeded)
    throw std::runtime_error("solve_box_qp_ipopt: expected Ipopt to initialise, got a failure");

  Ipopt::SmartPtr<BoxQpTnlp> nlp = new BoxQpTnlp(H, g, lower, upper);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));

  BoxQpReference out;
  out.status = status_name(status);
  out.success = status == Ipopt::Solve_Succeeded;
  if (nlp->finalized()) {
    out.x = nlp->x();
    out.objective = nlp->objective();
  } else {
    out.x = Eigen::VectorXd::Constant(g.size(), std::nan(""));
    out.objective = std::nan("");
  }
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  out.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  return out;
}

}  // namespace walkrun
