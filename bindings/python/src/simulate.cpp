// walkrun.simulate: the whole-body simulation of `walkrun simulate` (src/cli/simulate_command.cpp) without files:
// sim.json's figures and sim.csv's columns as NumPy arrays.
#include "bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "walkrun/core/planner.h"
#include "walkrun/core/replan.h"
#include "walkrun/core/step_adjust.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/sim_csv.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/simulation.h"

namespace walkrun::python {

namespace {

/// The closed loop's switches of walkrun.simulate (as the CLI's --no-replan, --no-step-adjust, --no-step-timing).
struct Loop {
  bool replan = true, step_adjust = true, step_adjust_given = false, step_timing = true;
};

/// SimulationOptions from the keyword options of walkrun.simulate; an unknown name is a TypeError.
SimulationOptions options_of(const py::dict& options, Loop& loop) {
  SimulationOptions o;
  for (const auto& [key, value] : options) {
    const std::string k = py::str(key);
    if (k == "replan") loop.replan = value.cast<bool>();
    else if (k == "step_adjust") {
      loop.step_adjust = value.cast<bool>();
      loop.step_adjust_given = true;
    } else if (k == "step_timing") loop.step_timing = value.cast<bool>();
    else if (k == "pushes") {
      // (T, FX, FY, FZ, DURATION) each, as --push T,FX,FY,FZ,DURATION; simulate() checks the values.
      for (const py::handle& item : value) {
        const auto v = item.cast<std::vector<double>>();
        if (v.size() != 5)
          throw py::value_error("pushes: expected (t, fx, fy, fz, duration) per push, got " + std::to_string(v.size()) +
                                " numbers");
        o.pushes.push_back(Push{v[0], v[4], Eigen::Vector3d(v[1], v[2], v[3])});
      }
    } else if (k == "floor_errors") {
      // (K, DZ) each, as --floor-error K,DZ; simulation_ground() checks them against the plan.
      for (const py::handle& item : value) {
        const auto t = item.cast<py::tuple>();
        if (t.size() != 2) throw py::value_error("floor_errors: expected (footstep, dz) per floor error, got " +
                                                 std::to_string(t.size()) + " values");
        o.floor_errors.push_back(FloorError{t[0].cast<int>(), t[1].cast<double>()});
      }
    } else if (k == "mass_error") o.mass_error = value.cast<double>();
    else if (k == "delay") o.delay = value.cast<double>();
    else if (k == "stop_time") {
      if (!value.is_none()) o.stop_time = value.cast<double>();
    } else if (k == "settle") o.settle = value.cast<double>();
    else if (k == "hold") o.hold = value.cast<double>();
    else if (k == "control_period") o.control_period = value.cast<double>();
    else if (k == "integrator_accuracy") o.integrator_accuracy = value.cast<double>();
    else if (k == "contact_fade") o.contact_fade = value.cast<double>();
    else if (k == "frame_period") o.frame_period = value.cast<double>();
    else if (k == "max_wall_seconds") o.max_wall_seconds = value.cast<double>();
    else if (k == "torque_limits") {
      // As `walkrun simulate --torque-limits`: enforce the URDF limits in the QP (off by default, as the thesis).
      if (value.cast<bool>()) o.controller.torque_limit_scale = 1.0;
    } else if (k == "joint_stops") o.joint_stops.enabled = value.cast<bool>();  // False: as --no-joint-stops
    else
      throw py::type_error("simulate() got an unexpected option '" + k +
                           "' (options: replan, step_adjust, step_timing, pushes, mass_error, floor_errors, delay, stop_time, "
                           "settle, hold, control_period, integrator_accuracy, contact_fade, frame_period, "
                           "max_wall_seconds, torque_limits, joint_stops)");
  }
  if (loop.step_adjust_given && loop.step_adjust && !loop.replan)
    throw py::value_error("step_adjust: expected the closed loop (replan=True), got step_adjust=True with replan=False");
  if (!loop.step_timing && !(loop.replan && loop.step_adjust))
    throw py::value_error("step_timing: expected the closed loop with step adjustment, got step_timing=False with " +
                          std::string(loop.replan ? "step_adjust=False" : "replan=False"));
  if (loop.replan && loop.step_adjust) {
    o.step_adjustment = StepAdjustmentOptions{};
    o.step_adjustment->adapt_timing = loop.step_timing;
  }
  return o;
}

}  // namespace

void init_simulate(py::module_& m) {
  m.def(
      "simulate",
      [](const PlanHandle& p, const std::string& robot_path, const std::string& scenario_name, const py::dict& options,
         const ScenarioHandle* scenario) {
        const std::string robot_file = robot_path.empty() ? toro_urdf_path().string() : robot_path;
        Loop loop;
        const SimulationOptions o = options_of(options, loop);
        if (loop.replan && scenario == nullptr)
          throw py::value_error("replan: expected a scenario to replan from (a walkrun.Plan carries none), got a "
                                "walkrun.Plan; pass the scenario, or replan=False for the open loop");
        SimulationResult r;
        nlohmann::json summary;
        {
          py::gil_scoped_release unlocked;
          const RobotModel robot = load_robot_model(robot_file);
          if (loop.replan) {  // as `walkrun simulate` without --no-replan: a Replanner of the scenario
            Replanner replanner(scenario->scenario);
            r = simulate(robot, replanner, o);
          } else {
            r = simulate(robot, *p.plan, o);
          }
          summary = simulation_json(r, summarize(r), scenario_name, robot_file, {}, "");
        }
        // sim.csv's columns: kSimulationCsvColumns, then tau_<joint> and q_<joint> per actuated joint.
        const auto n = static_cast<py::ssize_t>(r.ticks.size());
        py::dict columns;
        std::vector<py::array_t<double>> cols;
        const std::size_t fixed = kSimulationCsvColumns.size(), joints = r.joint_names.size();
        for (std::size_t c = 0; c < fixed + 2 * joints; ++c) cols.emplace_back(n);
        std::vector<double*> ptr;
        for (auto& a : cols) ptr.push_back(a.mutable_data());
        for (py::ssize_t k = 0; k < n; ++k) {
          const SimulationTick& t = r.ticks[static_cast<std::size_t>(k)];
          std::size_t c = 0;
          ptr[c++][k] = t.t;
          for (const Eigen::Vector3d* v : {&t.ref_com, &t.sim_com, &t.ref_dcm, &t.sim_dcm, &t.ref_vrp, &t.des_vrp,
                                           &t.left_force, &t.right_force})
            for (int i = 0; i < 3; ++i) ptr[c++][k] = (*v)(i);
          for (std::size_t j = 0; j < joints; ++j) ptr[c++][k] = t.torques(static_cast<Eigen::Index>(j));
          for (std::size_t j = 0; j < joints; ++j) ptr[c++][k] = t.joint_angles(static_cast<Eigen::Index>(j));
        }
        for (std::size_t c = 0; c < fixed; ++c) columns[py::str(std::string(kSimulationCsvColumns[c]))] = cols[c];
        for (std::size_t j = 0; j < joints; ++j) columns[py::str("tau_" + r.joint_names[j])] = cols[fixed + j];
        for (std::size_t j = 0; j < joints; ++j) columns[py::str("q_" + r.joint_names[j])] = cols[fixed + joints + j];
        return py::make_tuple(to_python(summary), columns, r.joint_names);
      },
      py::arg("plan"), py::arg("robot"), py::arg("scenario_name"), py::arg("options"), py::arg("scenario").none(true),
      "Simulates a plan (walkrun::simulate), in the closed loop from `scenario` unless options['replan'] is False; "
      "returns (sim.json dict, sim.csv columns dict, joint names).");
}

}  // namespace walkrun::python
