#pragma once
// Internal to walkrun::reports: the figures that make_figures() (figures.cpp) assembles, each drawn into a frame —
// plan (figures_plan.cpp), global system (figures_global_system.cpp), verification (figures_verification.cpp),
// scaling (figures_scaling.cpp), simulation (figures_simulation.cpp) and robustness (figures_robustness.cpp).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "figures.h"

class plstream;

namespace walkrun::report::figures_internal {

// Plan figures (thesis ch. 6), figures_plan.cpp
void draw_top_view(plstream& p, const Frame& f, const ReportData& d, const Series& s);
void draw_side_views(plstream& p, const Frame& f, const ReportData& d, const Series& full, const Series& s);
void draw_time_axes(plstream& p, const Frame& f, const ReportData& d, const Series& s,
                    const std::vector<int>& axes_shown);
void draw_forces(plstream& p, const Frame& f, const ReportData& d, const Series& s);
void draw_3d(plstream& p, const Frame& f, const ReportData& d, const Series& s);

// Global system heatmaps (thesis Figs. 5.3–5.5), figures_global_system.cpp
struct Blocks {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> rows, cols;  // [first, end) of each sequence
  std::vector<std::string> names;
};

Blocks sequence_blocks(const GlobalSystem& sys);

/// A matrix as a heatmap of sign and log10 magnitude; cells of one colour are merged along rows.
void draw_heatmap(plstream& p, const Frame& f, const Eigen::MatrixXd& m, const Blocks& blocks, bool square_cols,
                  const std::string& title, const std::string& xlab);

// Verification figures, figures_verification.cpp
void draw_ode(plstream& p, const Frame& f, const ReportData& d);
void draw_solvers(plstream& p, const Frame& f, const ReportData& d);

// Scaling study, figures_scaling.cpp
void draw_scaling(plstream& p, const Frame& f, const ReportData& d);

// Simulation (walkrun simulate; thesis Figs. 8.2/8.3), figures_simulation.cpp

/// One curve for drawing: NaN y values break the line.
struct Trace {
  std::vector<double> x, y;
};

struct SimCurves {
  double t0 = 0.0, t1 = 1.0;
  std::array<Trace, 3> ref_dcm, sim_dcm, ref_com, sim_com, des_vrp, err_dcm, err_com, err_vrp, lf, rf;
  Trace fz_sum;
  struct Group {
    std::string name;
    std::vector<std::string> joints;
    std::vector<Trace> tau;
  };
  std::vector<Group> torque_groups;
  bool legs_named = true;
  std::vector<PhaseInfo> phases;  ///< the plan's phases as the run kept them (phases_as_run), shaded behind the traces
};

SimCurves sim_curves(const SimRun& s, std::size_t n);

/// Reference and simulated DCM or CoM per axis with the desired VRP (Figs. 8.2/8.3).
void draw_sim_tracking(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c, bool dcm);
void draw_sim_errors(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c);
void draw_sim_forces(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c);
void draw_sim_torques(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c);
void draw_peak_torques(plstream& p, const Frame& f, const SimRun& s);

// Robustness scans (walkrun robustness), figures_robustness.cpp

/// The largest survived push (m g) against its direction for one phase class, every mode of the scan (polar).
void draw_robustness_polar(plstream& p, const Frame& f, const RobustnessRun& r, const std::string& phase);

// Running torque study (walkrun torque-study), figures_torque_study.cpp

/// Per running step length, the running peak |τ| / URDF limit without limits against T_s, one curve per
/// touchdown/apex pair; a cross marks a variant that fails walkrun verify.
void draw_torque_study(plstream& p, const Frame& f, const TorqueStudy& t);

}  // namespace walkrun::report::figures_internal
