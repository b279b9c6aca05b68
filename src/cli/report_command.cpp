// walkrun report DIR [--scenario FILE]: DIR/report.html and DIR/report.pdf from what plan, verify and scale
// wrote there (include/walkrun/reports/report.h). Exit status 0, 2 on bad input (nothing written), 1 otherwise.
#include <fmt/core.h>
#include <iostream>
#include <memory>

#include "commands.h"
#include "walkrun/reports/report.h"

namespace walkrun::cli {

/// Writes DIR/report.html and DIR/report.pdf and prints their paths; `plan|verify … --report` call it after
/// writing their own files (with the scenario they read, so that it need not be recorded in DIR).
int run_report(const std::string& dir, const std::string& scenario) {
  ReportOptions o;
  if (!scenario.empty()) o.scenario = scenario;
  ReportResult r;
  try {
    r = write_report(dir, o);
  } catch (const ReportInputError& e) {
    throw BadInput{e.what()};
  }
  std::cout << fmt::format("walkrun report: {}{} figures, {} tables, {} PDF pages in {:.2f} s -> {}, {}\n",
                           r.has_verification || r.has_simulation ? (r.passed ? "PASS, " : "FAIL, ") : "", r.figures.size(),
                           r.tables.size(), r.pdf_pages, r.seconds, r.html.string(), r.pdf.string());
  return 0;
}

Command add_report_command(CLI::App& app) {
  struct Args {
    std::string dir, scenario;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "report", "Write DIR/report.html and DIR/report.pdf from the outputs of plan, verify and scale in DIR");
  sub->add_option("DIR", args->dir, "Directory written by walkrun plan/verify/scale --out DIR")->required();
  sub->add_option("--scenario", args->scenario,
                  "Scenario to re-plan (default: the one recorded in DIR/plan.json or DIR/verify.json)");
  return {sub, [args] { return run_report(args->dir, args->scenario); }};
}

}  // namespace walkrun::cli
