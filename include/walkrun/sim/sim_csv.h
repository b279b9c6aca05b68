#pragma once
/// @file
/// The fixed columns of sim.csv (docs/formats.md), shared by its writer (sim_output.h) and the report's reader;
/// a `tau_<joint>` column per actuated joint follows them.

#include <array>
#include <string_view>

namespace walkrun {

/// sim.csv's first 25 columns, in order: plan time, then reference/simulated CoM and DCM, reference and desired VRP,
/// and the contact force of each foot, each as x, y, z (SI units).
inline constexpr std::array<std::string_view, 25> kSimulationCsvColumns = {
    "t",         "ref_com_x", "ref_com_y", "ref_com_z", "sim_com_x", "sim_com_y", "sim_com_z", "ref_dcm_x", "ref_dcm_y",
    "ref_dcm_z", "sim_dcm_x", "sim_dcm_y", "sim_dcm_z", "ref_vrp_x", "ref_vrp_y", "ref_vrp_z", "des_vrp_x", "des_vrp_y",
    "des_vrp_z", "lfoot_fx",  "lfoot_fy",  "lfoot_fz",  "rfoot_fx",  "rfoot_fy",  "rfoot_fz"};

}  // namespace walkrun
