#include "walkrun/verify/ode_check.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"

namespace walkrun {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Rhs = std::function<Vector6d(double, const Vector6d&)>;

/// One CVODE instance for a 6-dimensional system (RAII over the SUNDIALS C objects).
class Integrator {
 public:
  Integrator(double rtol, double atol) {
    check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    y_ = N_VNew_Serial(6, ctx_);
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    WALKRUN_CHECK(y_ != nullptr && mem_ != nullptr, "CVODE allocation");
    N_VConst(0.0, y_);
    check(CVodeInit(mem_, &Integrator::rhs, 0.0, y_), "CVodeInit");
    check(CVodeSStolerances(mem_, rtol, atol), "CVodeSStolerances");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    A_ = SUNDenseMatrix(6, 6, ctx_);
    ls_ = SUNLinSol_Dense(y_, A_, ctx_);
    check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
    check(CVodeSetMaxNumSteps(mem_, 1000000), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxOrd(mem_, 12), "CVodeSetMaxOrd");
  }
  ~Integrator() {
    long steps = 0, evals = 0;
    CVodeGetNumSteps(mem_, &steps);
    CVodeGetNumRhsEvals(mem_, &evals);
    CVodeFree(&mem_);
    SUNLinSolFree(ls_);
    SUNMatDestroy(A_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// (Re)starts at (t0, y0) with the right-hand side f.
  void start(double t0, const Vector6d& y0, Rhs f) {
    accumulate();
    f_ = std::move(f);
    std::copy(y0.data(), y0.data() + 6, N_VGetArrayPointer(y_));
    check(CVodeReInit(mem_, t0, y_), "CVodeReInit");
  }
  /// Integrates to `tout`, stopping exactly there (no overshoot past a phase boundary).
  Vector6d advance(double tout, const std::string& where) {
    check(CVodeSetStopTime(mem_, tout), "CVodeSetStopTime");
    double t = 0.0;
    const int flag = CVode(mem_, tout, y_, &t, CV_NORMAL);
    if (flag < 0) throw std::runtime_error("CVODE failed in " + where + " (flag " + std::to_string(flag) + ")");
    Vector6d y;
    std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + 6, y.data());
    return y;
  }
  void totals(long& steps, long& evals) {
    accumulate();
    steps = steps_;
    evals = evals_;
  }

 private:
  static int rhs(double t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<Integrator*>(self);
    Vector6d s;
    std::copy(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + 6, s.data());
    const Vector6d d = me->f_(t, s);
    std::copy(d.data(), d.data() + 6, N_VGetArrayPointer(ydot));
    return 0;
  }
  void accumulate() {
    // CVodeReInit resets the counters; keep a running total.
    long steps = 0, evals = 0;
    CVodeGetNumSteps(mem_, &steps);
    CVodeGetNumRhsEvals(mem_, &evals);
    steps_ += steps;
    evals_ += evals;
  }
  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string(what) + " failed (flag " + std::to_string(flag) + ")");
  }
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  Rhs f_;
  long steps_ = 0, evals_ = 0;
};

bool is_walking(const PlanPhase& p) {
  return p.kind == PhaseKind::double_support || p.kind == PhaseKind::single_support;
}

double max_abs(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

}  // namespace

double OdeCheckReport::max_com(PhaseKind kind) const {
  double m = 0.0;
  for (const OdePhaseDeviation& p : phases)
    if (p.kind == kind) m = std::max(m, p.com);
  return m;
}
double OdeCheckReport::max_dcm(PhaseKind kind) const {
  double m = 0.0;
  for (const OdePhaseDeviation& p : phases)
    if (p.kind == kind) m = std::max(m, p.dcm);
  return m;
}

OdeCheckReport ode_check(const Plan& plan, const OdeCheckOptions& o) {
  if (!(o.rtol > 0.0 && o.atol > 0.0))
    throw std::invalid_argument("ode_check: expected positive tolerances, got rtol " + std::to_string(o.rtol) +
                                " and atol " + std::to_string(o.atol));
  if (o.samples_per_phase < 1)
    throw std::invalid_argument("ode_check: expected at least 1 sample per phase, got " +
                                std::to_string(o.samples_per_phase));
  const PlanConstants& c = plan.constants();
  const double b = c.b;
  const Eigen::Vector3d gravity(0.0, 0.0, -c.gravity);
  OdeCheckReport report;
  Integrator ode(o.rtol, o.atol);
  const std::vector<PlanPhase>& phases = plan.phases();
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const PlanPhase& ph = phases[i];
    const double T = ph.duration();
    const PlanSample s0 = plan.evaluate_in_phase(i, 0.0);
    const std::string where = "phase " + std::to_string(i) + " (" + to_string(ph.kind) + ")";
    OdePhaseDeviation dev{i, ph.gait, ph.kind, 0.0, 0.0};
    Vector6d y0;
    if (is_walking(ph)) {
      // y = [x, ξ]: (3.2) ẋ = (ξ − x)/b, (3.7) ξ̇ = (ξ − v)/b with the planned v(t).
      y0 << s0.com, s0.dcm;
      ode.start(0.0, y0, [&plan, i, b](double t, const Vector6d& y) {
        const Eigen::Vector3d v = plan.evaluate_in_phase(i, t).vrp;
        Vector6d d;
        d << (y.tail<3>() - y.head<3>()) / b, (y.tail<3>() - v) / b;
        return d;
      });
    } else {
      // y = [x, ẋ]: (4.1) ẍ = F_leg/m + g with the planned leg force.
      y0 << s0.com, s0.com_velocity;
      ode.start(0.0, y0, [&plan, i, &c, gravity](double t, const Vector6d& y) {
        Vector6d d;
        d << y.tail<3>(), plan.evaluate_in_phase(i, t).leg_force / c.mass + gravity;
        return d;
      });
    }
    for (int k = 1; k <= o.samples_per_phase; ++k) {
      const double t = T * k / o.samples_per_phase;
      const Vector6d y = ode.advance(t, where);
      const PlanSample p = plan.evaluate_in_phase(i, t);
      const Eigen::Vector3d dcm = is_walking(ph) ? Eigen::Vector3d(y.tail<3>()) : Eigen::Vector3d(y.head<3>() + b * y.tail<3>());
      dev.com = std::max(dev.com, max_abs(y.head<3>() - p.com));
      dev.dcm = std::max(dev.dcm, max_abs(dcm - p.dcm));
    }
    report.phases.push_back(dev);
  }
  if (o.whole_plan) {
    // No restarts: ẍ = F_leg(t)/m + g over the whole plan from the start state.
    Vector6d y0;
    const PlanSample s0 = plan.evaluate(0.0);
    y0 << s0.com, s0.com_velocity;
    const auto rhs = [&plan, &c, gravity](double t, const Vector6d& y) {
      Vector6d d;
      d << y.tail<3>(), plan.evaluate(t).leg_force / c.mass + gravity;
      return d;
    };
    report.whole_plan_com = 0.0;
    Vector6d y = y0;
    for (std::size_t i = 0; i < phases.size(); ++i) {
      const PlanPhase& ph = phases[i];
      // At each phase boundary the leg force's higher derivatives jump (a touchdown, a takeoff): CVODE restarts
      // there from its *own* state y (never the plan's), at order 1, so that its multistep history does not span
      // the kink — a history across it made the corrector fail at h = 3e-13 in a full-domain sweep (seed 2341).
      ode.start(ph.t0, y, rhs);
      for (int k = 1; k <= o.samples_per_phase; ++k) {
        const double t = k == o.samples_per_phase ? ph.t1 : ph.t0 + ph.duration() * k / o.samples_per_phase;
        y = ode.advance(t, "the whole-plan integration, phase " + std::to_string(i));
        report.whole_plan_com = std::max(report.whole_plan_com, max_abs(y.head<3>() - plan.evaluate(t).com));
      }
    }
  }
  ode.totals(report.steps, report.rhs_evaluations);
  return report;
}

}  // namespace walkrun
