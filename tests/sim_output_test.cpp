// Simulation statistics and writers: RMS/max against hand-computed values on a synthetic run, the CSV header and
// row count, the JSON keys of issue 8.
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <sstream>

#include "walkrun/sim/sim_output.h"

using namespace walkrun;

namespace {

/// Four ticks with DCM x errors 1, −1, 3, −3 mm (RMS √5), CoM y errors 2 mm, one failed QP (NaN VRP).
SimulationResult synthetic() {
  SimulationResult r;
  r.joint_names = {"a", "b"};
  r.torque_limits = {10.0, 20.0};
  const double ex[4] = {1e-3, -1e-3, 3e-3, -3e-3};
  for (int k = 0; k < 4; ++k) {
    SimulationTick t;
    t.t = 0.001 * k;
    t.ref_com = t.ref_dcm = t.ref_vrp = Eigen::Vector3d(1, 2, 3);
    t.sim_com = t.ref_com + Eigen::Vector3d(0, 2e-3, 0);
    t.sim_dcm = t.ref_dcm + Eigen::Vector3d(ex[k], 0, 0);
    t.des_vrp = k == 3 ? Eigen::Vector3d::Constant(std::nan("")) : Eigen::Vector3d(t.ref_vrp + Eigen::Vector3d(0, 0, 4e-3));
    t.left_force = Eigen::Vector3d(0, 0, 100);
    t.right_force = Eigen::Vector3d::Zero();
    t.torques = Eigen::Vector2d(k - 2.0, 5.0 * k);
    t.joint_angles = Eigen::Vector2d(0.1 * k, -0.25);
    r.ticks.push_back(t);
    r.qp_seconds.push_back(1e-6 * (k + 1));
    r.tick_seconds.push_back(1e-4 * (k + 1));
  }
  r.plan_duration = 0.003;  // all four ticks are the plan's
  r.simulated_seconds = 4e-3;
  r.wall_seconds = 2e-3;
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(summary_matches_hand_computed_statistics) {
  const SimulationSummary s = summarize(synthetic());
  // Rounding only: sums of four squares of O(1) numbers in mm.
  BOOST_TEST(std::abs(s.rms_dcm_mm.x() - std::sqrt(5.0)) < 1e-12);
  BOOST_TEST(std::abs(s.max_dcm_mm.x() - 3.0) < 1e-12);
  BOOST_TEST(std::abs(s.rms_com_mm.y() - 2.0) < 1e-12);
  BOOST_TEST(s.rms_dcm_mm.y() == 0.0);
  // The NaN tick is left out of the VRP statistics: 4 mm on the other three.
  BOOST_TEST(std::abs(s.rms_vrp_mm.z() - 4.0) < 1e-12);
  BOOST_TEST(s.peak_torque[0] == 2.0);
  BOOST_TEST(s.peak_torque[1] == 15.0);
  // Nearest-rank quantiles of {1, 2, 3, 4} µs: median 2, p99 4, max 4.
  BOOST_TEST(std::abs(s.qp_median_us - 2.0) < 1e-9);
  BOOST_TEST(std::abs(s.qp_p99_us - 4.0) < 1e-9);
  BOOST_TEST(std::abs(s.qp_max_us - 4.0) < 1e-9);
  BOOST_TEST(s.ticks == 4);
}

BOOST_AUTO_TEST_CASE(top_speed_is_the_fastest_one_second_mean_of_the_horizontal_com) {
  // 3 s at 1 kHz: the simulated CoM moves at 1 m/s along x, then 3 m/s along a 45° diagonal from t = 1.5 s, with a
  // ±0.2 m/s oscillation of period 1/3 s (a stride) on top; the plan's at 2 m/s along y, and up and down in z
  // (which does not count). A 1 s window covers 3 whole periods, so the oscillation averages out: sim 3 m/s, plan
  // 2 m/s, up to the window's sampling (the first tick ≥ t + 1 s is exactly t + 1 s on this grid; rounding only).
  SimulationResult r;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  for (int k = 0; k <= 3000; ++k) {
    SimulationTick t;
    t.t = 0.001 * k;
    const double v = (t.t < 1.5 ? 1.0 : 3.0) + 0.2 * std::cos(2.0 * M_PI * 3.0 * t.t);
    const Eigen::Vector2d dir = t.t < 1.5 ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(M_SQRT1_2, M_SQRT1_2);
    if (k > 0) at += 0.001 * v * dir;  // rectangle rule
    t.sim_com = Eigen::Vector3d(at.x(), at.y(), 0.9);
    t.ref_com = Eigen::Vector3d(0.0, 2.0 * t.t, 0.9 + 0.1 * std::sin(t.t));
    t.sim_dcm = t.ref_dcm = t.ref_vrp = t.des_vrp = Eigen::Vector3d::Zero();
    r.ticks.push_back(t);
  }
  const SimulationSummary s = summarize(r);
  // The oscillation's integral over 1 s, sampled by the rectangle rule, leaves ≤ 0.2·2π·3·0.001/2 ≈ 2e-3 m/s.
  BOOST_TEST(std::abs(s.sim_top_speed - 3.0) < 3e-3);
  BOOST_TEST(std::abs(s.ref_top_speed - 2.0) < 1e-9);
  // Shorter than the window: no top speed.
  r.ticks.resize(500);
  BOOST_TEST(summarize(r).sim_top_speed == 0.0);
}

BOOST_AUTO_TEST_CASE(the_hold_after_the_plan_is_summarized_separately) {
  // The synthetic run with a plan of 2 ms: ticks 0, 1, 2 ms are the plan's (DCM x errors 1, −1, 3 mm: RMS √(11/3)),
  // the tick at 3 ms is the hold's (−3 mm, and its QP failed: no VRP statistics there).
  SimulationResult r = synthetic();
  r.plan_duration = 0.002;
  const SimulationSummary s = summarize(r);
  BOOST_TEST(std::abs(s.rms_dcm_mm.x() - std::sqrt(11.0 / 3.0)) < 1e-12);
  BOOST_TEST(std::abs(s.max_dcm_mm.x() - 3.0) < 1e-12);
  BOOST_TEST(s.hold.ticks == 1);
  BOOST_TEST(std::abs(s.hold.rms_dcm_mm.x() - 3.0) < 1e-12);
  BOOST_TEST(std::abs(s.hold.rms_com_mm.y() - 2.0) < 1e-12);
  BOOST_TEST(s.hold.rms_vrp_mm.z() == 0.0);
  BOOST_TEST(s.peak_torque[1] == 15.0);  // the hold's torques count for the peaks
  const nlohmann::json j = simulation_json(r, s, "a.yaml", "b.urdf", {}, "");
  BOOST_TEST(j["hold"]["ticks"].get<int>() == 1);
  BOOST_TEST(j["hold"]["rms_mm"]["dcm"][0].get<double>() == s.hold.rms_dcm_mm.x());
}

BOOST_AUTO_TEST_CASE(joints_past_their_urdf_range_are_reported) {
  // The synthetic run's angles: joint a 0, 0.1, 0.2, 0.3 rad, joint b −0.25 rad at every tick. With a in
  // [−1, 0.25] and b in [0, 1], a ends 0.05 rad above its range and b stays 0.25 rad below its: b is the worst
  // (the values by hand; 1e-12: one subtraction of numbers below 1).
  SimulationResult r = synthetic();
  r.joint_lower = {-1.0, 0.0};
  r.joint_upper = {0.25, 1.0};
  const SimulationSummary s = summarize(r);
  BOOST_TEST_REQUIRE(s.joint_min.size() == 2u);
  BOOST_TEST(s.joint_min[0] == 0.0);
  BOOST_TEST(std::abs(s.joint_max[0] - 0.3) < 1e-12);
  BOOST_TEST(s.joint_min[1] == -0.25);
  BOOST_TEST(s.joint_max[1] == -0.25);
  BOOST_TEST(s.beyond_joint_range_joint == 1);
  BOOST_TEST(std::abs(s.max_beyond_joint_range - 0.25) < 1e-12);
  const nlohmann::json j = simulation_json(r, s, "a.yaml", "b.urdf", {}, "");
  BOOST_TEST(j["max_beyond_joint_range"]["joint"].get<std::string>() == "b");
  BOOST_TEST(std::abs(j["max_beyond_joint_range"]["rad"].get<double>() - 0.25) < 1e-12);
  BOOST_TEST(std::abs(j["joint_range_rad"]["a"]["max"].get<double>() - 0.3) < 1e-12);
  BOOST_TEST(j["joint_range_rad"]["a"]["upper"].get<double>() == 0.25);
  // Widened to hold both, nothing is past its range; without limits nothing is compared.
  r.joint_lower = {-1.0, -1.0};
  r.joint_upper = {1.0, 1.0};
  BOOST_TEST(summarize(r).max_beyond_joint_range == 0.0);
  BOOST_TEST(summarize(r).beyond_joint_range_joint == -1);
  r.joint_lower.clear();
  r.joint_upper.clear();
  BOOST_TEST(summarize(r).beyond_joint_range_joint == -1);
  BOOST_TEST(simulation_json(r, summarize(r), "a.yaml", "b.urdf", {}, "")["max_beyond_joint_range"]["joint"].is_null());
}

BOOST_AUTO_TEST_CASE(csv_and_json_have_the_issue_formats) {
  const SimulationResult r = synthetic();
  std::ostringstream os;
  write_simulation_csv(os, r);
  const std::string csv = os.str();
  BOOST_TEST(csv.substr(0, csv.find('\n')) ==
             "t,ref_com_x,ref_com_y,ref_com_z,sim_com_x,sim_com_y,sim_com_z,ref_dcm_x,ref_dcm_y,ref_dcm_z,sim_dcm_x,"
             "sim_dcm_y,sim_dcm_z,ref_vrp_x,ref_vrp_y,ref_vrp_z,des_vrp_x,des_vrp_y,des_vrp_z,lfoot_fx,lfoot_fy,"
             "lfoot_fz,rfoot_fx,rfoot_fy,rfoot_fz,tau_a,tau_b,q_a,q_b");
  // The second tick's row ends with its torques (−1, 5) and joint angles (0.1, −0.25).
  BOOST_TEST(csv.find(",-1,5,0.1,-0.25\n") != std::string::npos);
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') == 6);  // header, 4 ticks, the provenance line
  BOOST_TEST(csv.find("\n# walkrun provenance: scenario none, walkrun ") != std::string::npos);
  const nlohmann::json j = simulation_json(r, summarize(r), "s.yaml", "r.urdf", {"snapshots/walk_to_run.png"}, "");
  for (const char* key : {"rms_mm", "max_mm", "peak_torque", "fell", "realtime_factor", "qp", "snapshots"})
    BOOST_TEST(j.contains(key), key);
  for (const char* key : {"dcm", "com", "vrp"}) BOOST_TEST(j["rms_mm"][key].size() == 3u);
  for (const char* key : {"median_us", "p99_us", "max_us", "failures"}) BOOST_TEST(j["qp"].contains(key), key);
  BOOST_TEST(j["realtime_factor"].get<double>() == 2.0);
  BOOST_TEST(j["animation"].is_null());
  BOOST_TEST(j["fell_at"].is_null());
  for (const char* key : {"sim", "plan", "window_s"}) BOOST_TEST(j["top_speed_mps"].contains(key), key);
}

BOOST_AUTO_TEST_CASE(sim_csv_refuses_a_tick_without_joint_angles) {
  SimulationResult r = synthetic();
  r.ticks[2].joint_angles.resize(0);
  std::ostringstream os;
  BOOST_CHECK_THROW(write_simulation_csv(os, r), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_run_without_ticks_summarizes_to_zero) {
  SimulationResult r;
  r.joint_names = {"a"};
  r.torque_limits = {1.0};
  const SimulationSummary s = summarize(r);
  BOOST_TEST(s.ticks == 0);
  BOOST_TEST(s.rms_dcm_mm.norm() == 0.0);
}

BOOST_AUTO_TEST_CASE(sim_csv_refuses_a_non_finite_number_naming_its_column_and_tick) {
  // des_vrp is NaN by definition on a tick whose QP failed (synthetic() has one): written as nan, accepted.
  SimulationResult r = synthetic();
  std::ostringstream ok;
  BOOST_CHECK_NO_THROW(write_simulation_csv(ok, r));
  r.ticks[2].sim_com.y() = std::nan("");
  std::ostringstream bad;
  try {
    write_simulation_csv(bad, r);
    BOOST_FAIL("wrote a NaN CoM");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()) == "sim.csv: sim_com_y at t = 0.002 s: expected a finite number, got nan");
  }
  r = synthetic();
  r.ticks[1].torques(1) = INFINITY;
  try {
    write_simulation_csv(bad, r);
    BOOST_FAIL("wrote an infinite torque");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()) == "sim.csv: tau_b at t = 0.001 s: expected a finite number, got inf");
  }
}

BOOST_AUTO_TEST_CASE(peak_torques_are_split_by_the_plans_gait_without_stand_or_hold) {
  // Six ticks, plan 4 ms: stand (0 ms), walk (1, 2 ms), run (3, 4 ms), then the hold (5 ms) whose clamped reference
  // still reads `run`. Each tick's torques are distinct, so a tick counted in the wrong gait changes a peak:
  // walk peaks |−7|, 4 (ticks 1, 2), run peaks 6, |−9| (ticks 3, 4); the stand tick (50) and the hold (100) in
  // neither, but in the overall peak.
  SimulationResult r;
  r.joint_names = {"a", "b"};
  r.torque_limits = {10.0, 20.0};
  r.robot_mass = 79.2;
  const Gait gaits[6] = {Gait::stand, Gait::walk, Gait::walk, Gait::run, Gait::run, Gait::run};
  const double a[6] = {50.0, -7.0, 3.0, 6.0, 1.0, 100.0}, b[6] = {-50.0, 2.0, 4.0, -5.0, -9.0, 100.0};
  for (int k = 0; k < 6; ++k) {
    SimulationTick t;
    t.t = 0.001 * k;
    t.gait = gaits[k];
    t.torques = Eigen::Vector2d(a[k], b[k]);
    t.joint_angles = Eigen::Vector2d::Zero();
    r.ticks.push_back(t);
  }
  r.plan_duration = 0.004;
  const SimulationSummary s = summarize(r);
  BOOST_TEST(s.walk_ticks == 2);
  BOOST_TEST(s.run_ticks == 2);
  BOOST_TEST(s.peak_torque_walk == (std::vector<double>{7.0, 4.0}), boost::test_tools::per_element());
  BOOST_TEST(s.peak_torque_run == (std::vector<double>{6.0, 9.0}), boost::test_tools::per_element());
  BOOST_TEST(s.peak_torque[0] == 100.0);  // the overall peak keeps the hold
  const nlohmann::json j = simulation_json(r, s, "a.yaml", "b.urdf", {}, "");
  BOOST_TEST(j["peak_torque_by_gait"]["walk"]["a"].get<double>() == 7.0);
  BOOST_TEST(j["peak_torque_by_gait"]["run"]["b"].get<double>() == 9.0);
  BOOST_TEST(j["peak_torque_by_gait"]["walk_ticks"].get<int>() == 2);
  BOOST_TEST(j["robot_mass_kg"].get<double>() == 79.2);
  // A walking-only run: no run peaks, written as null (not zeros, which would read as a measured 0 N m).
  for (SimulationTick& t : r.ticks)
    if (t.gait == Gait::run) t.gait = Gait::walk;
  const SimulationSummary w = summarize(r);
  BOOST_TEST(w.peak_torque_run.empty());
  BOOST_TEST(w.peak_torque_walk == (std::vector<double>{7.0, 9.0}), boost::test_tools::per_element());
  BOOST_TEST(simulation_json(r, w, "a.yaml", "b.urdf", {}, "")["peak_torque_by_gait"]["run"].is_null());
}
