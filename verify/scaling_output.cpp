// The output of the sparse-solve scaling study (issue 7): scaling.csv (one row per size and method) and
// scaling.json (options, sizes with their stages and methods, fits, machine).
#include "walkrun/verify/scaling.h"
#include "walkrun/io/provenance_json.h"

#include <cstdio>
#include <ostream>

namespace walkrun {

// --- output ----------------------------------------------------------------------------------------------------

const char* scaling_csv_header() {
  return "sequences,walks,runs,footsteps,phases,waypoints,targets,unknowns,nonzeros,lower_bandwidth,upper_bandwidth,"
         "timeline_s,vertical_s,flights_s,assembly_s,solve_global_system_s,method,status,repeats,setup_s,factor_s,"
         "solve_s,total_s,cpu_s,us_per_waypoint,factor_nonzeros,fill_in,memory_bytes,memory_source,residual,"
         "bordered_residual,max_difference,skip_reason";
}

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

}  // namespace

void write_scaling_csv(const ScalingStudy& study, std::ostream& out) {
  out << scaling_csv_header() << '\n';
  for (const ScalingSize& s : study.sizes)
    for (const MethodResult& r : s.methods) {
      out << s.sequences << ',' << s.walks << ',' << s.runs << ',' << s.footsteps << ',' << s.phases << ','
          << s.waypoints << ',' << s.targets << ',' << s.unknowns << ',' << s.nonzeros << ',' << s.lower_bandwidth
          << ',' << s.upper_bandwidth << ',' << num(s.timeline_seconds) << ',' << num(s.vertical_seconds) << ','
          << num(s.flights_seconds) << ',' << num(s.assembly_seconds()) << ',' << num(s.solve_global_system_seconds)
          << ',' << to_string(r.method) << ',' << (r.skipped ? "skipped" : "ok") << ',';
      if (r.skipped) {
        out << ",,,,,,,,," << num(r.memory_bytes) << ',' << r.memory_source << ",,,," << csv_text(r.skip_reason);
      } else {
        out << r.repeats << ',' << num(r.setup_seconds) << ',' << num(r.factor_seconds) << ','
            << num(r.solve_seconds) << ',' << num(r.total_seconds) << ',' << num(r.cpu_seconds) << ','
            << num(r.us_per_waypoint) << ','
            << r.factor_nonzeros << ',' << num(r.fill_in) << ',' << num(r.memory_bytes) << ',' << r.memory_source
            << ',' << num(r.residual) << ',' << num(r.bordered_residual) << ',' << num(r.max_difference) << ',';
      }
      out << '\n';
    }
  out << provenance_comment(current_provenance(0)) << '\n';  // a study of generated scenarios, no one scenario
}

nlohmann::json scaling_json(const ScalingStudy& study) {
  const ScalingOptions& o = study.options;
  nlohmann::json j;
  j["options"] = {{"sequences", o.sequences},
                  {"methods", [&] {
                     std::vector<std::string> v;
                     for (ScalingMethod m : o.methods) v.emplace_back(to_string(m));
                     return v;
                   }()},
                  {"min_repeats", o.min_repeats},
                  {"max_repeats", o.max_repeats},
                  {"min_seconds", o.min_seconds},
                  {"max_seconds", o.max_seconds},
                  {"dense_memory_limit_bytes", o.dense_memory_limit},
                  {"dense_time_limit_s", o.dense_time_limit},
                  {"fit_min_waypoints", o.fit_min_waypoints}};
  nlohmann::json sizes = nlohmann::json::array();
  for (const ScalingSize& s : study.sizes) {
    nlohmann::json js = {{"sequences", s.sequences},
                         {"walks", s.walks},
                         {"runs", s.runs},
                         {"footsteps", s.footsteps},
                         {"phases", s.phases},
                         {"waypoints", s.waypoints},
                         {"targets", s.targets},
                         {"unknowns", s.unknowns},
                         {"nonzeros", s.nonzeros},
                         {"lower_bandwidth", s.lower_bandwidth},
                         {"upper_bandwidth", s.upper_bandwidth},
                         {"stages",
                          {{"repeats", s.stage_repeats},
                           {"timeline_s", s.timeline_seconds},
                           {"vertical_s", s.vertical_seconds},
                           {"flights_s", s.flights_seconds},
                           {"assemble_s", s.assemble_seconds},
                           {"bordered_s", s.bordered_seconds},
                           {"assembly_s", s.assembly_seconds()},
                           {"solve_global_system_s", s.solve_global_system_seconds}}}};
    nlohmann::json ms = nlohmann::json::array();
    for (const MethodResult& r : s.methods) {
      nlohmann::json jm = {{"method", to_string(r.method)}, {"status", r.skipped ? "skipped" : "ok"}};
      if (r.skipped) {
        jm["skip_reason"] = r.skip_reason;
        jm["required_bytes"] = r.memory_bytes;
      } else {
        jm.update({{"repeats", r.repeats},
                   {"setup_s", r.setup_seconds},
                   {"factor_s", r.factor_seconds},
                   {"solve_s", r.solve_seconds},
                   {"total_s", r.total_seconds},
                   {"cpu_s", r.cpu_seconds},
                   {"us_per_waypoint", r.us_per_waypoint},
                   {"factor_nonzeros", r.factor_nonzeros},
                   {"fill_in", r.fill_in},
                   {"memory_bytes", r.memory_bytes},
                   {"memory_source", r.memory_source},
                   {"residual", r.residual},
                   {"bordered_residual", r.bordered_residual},
                   {"max_difference", r.max_difference}});
      }
      ms.push_back(std::move(jm));
    }
    js["methods"] = std::move(ms);
    sizes.push_back(std::move(js));
  }
  j["sizes"] = std::move(sizes);
  nlohmann::json fits = nlohmann::json::array();
  for (const ScalingFit& f : study.fits)
    fits.push_back({{"quantity", f.quantity},
                    {"exponent", f.exponent},
                    {"points", f.points},
                    {"from_waypoints", f.from_waypoints},
                    {"to_waypoints", f.to_waypoints}});
  j["fits"] = std::move(fits);
  j["wall_s"] = study.wall_seconds;
  j["peak_rss_bytes"] = study.peak_rss_bytes;
  j["machine"] = {{"hardware_threads", study.hardware_threads},
                  {"load_average_before", study.load_before},
                  {"load_average_after", study.load_after},
                  {"first_touch_gb_per_s", study.first_touch_gb_per_s}};
  j["provenance"] = provenance_json(current_provenance(0));
  return j;
}

}  // namespace walkrun
