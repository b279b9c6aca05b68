// Reports (issue 6): walkrun::write_report on the thesis scenario's plan and verification, checked the way a
// reader sees them — pdfinfo reads the PDF with the expected page count, pdftoppm renders every page and no page
// is blank, headless Chromium loads the HTML, every figure has a non-zero size and the screenshot is not blank —
// plus a failing verification (FAIL at the top), a verify-only directory, a scaling study and bad input.
#include <png.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "walkrun/io/plan_writer.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/reports/report.h"
#include "walkrun/verify/scaling.h"
#include "walkrun/verify/verify.h"

namespace fs = std::filesystem;
using namespace walkrun;

namespace {

const fs::path kThesis = fs::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("walkrun-report-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs a shell command; returns its exit status and stdout.
std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* f = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  BOOST_REQUIRE_MESSAGE(f != nullptr, "cannot run " << cmd);
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  const int rc = ::pclose(f);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

bool have(const std::string& tool) { return run("command -v " + tool).first == 0; }

/// Grey-level variance (0–255²) of a PNG: ≈ 0 for a blank page.
double png_variance(const fs::path& file) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  BOOST_REQUIRE_MESSAGE(png_image_begin_read_from_file(&img, file.c_str()) != 0, "cannot read " << file);
  img.format = PNG_FORMAT_GRAY;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  BOOST_REQUIRE(png_image_finish_read(&img, nullptr, px.data(), 0, nullptr) != 0);
  double sum = 0, sum2 = 0;
  for (unsigned char v : px) sum += v, sum2 += double(v) * v;
  const double n = static_cast<double>(px.size());
  return sum2 / n - (sum / n) * (sum / n);
}

/// plan + verify of the thesis scenario written as `walkrun plan` and `walkrun verify` write them, with the
/// scenario recorded.
void write_plan_and_verify(const fs::path& dir, bool plan_files = true, bool passed = true) {
  const Scenario s = load_scenario(kThesis);
  if (plan_files) {
    const PlanStages st = plan_stages(s);
    const Plan plan = build_plan(st);
    nlohmann::json j = plan_json(plan);
    j["global_system"] = global_system_json(st.system, st.solution);
    j["scenario"] = fs::absolute(kThesis).string();
    write_files_atomically({{dir / "trajectory.csv", [&](std::ostream& o) { write_trajectory_csv(plan, 0.001, o); }},
                            {dir / "plan.json", [&](std::ostream& o) { o << j.dump(2); }}});
  }
  VerifyOptions o;
  o.symbolic_samples = 5;
  nlohmann::json v = verify_json(verify_scenario(s, o), "thesis.yaml");
  v["scenario_path"] = fs::absolute(kThesis).string();
  if (!passed) {
    v["passed"] = false;
    v["conditions"][2]["value"] = 3e-6;
    v["conditions"][2]["passed"] = false;
    v["failures"] = {"conditions: " + v["conditions"][2]["name"].get<std::string>()};
  }
  std::ofstream(dir / "verify.json") << v.dump(2);
}

int pdf_pages(const fs::path& pdf) {
  const auto [rc, out] = run("pdfinfo '" + pdf.string() + "'");
  BOOST_REQUIRE_MESSAGE(rc == 0, "pdfinfo cannot read " << pdf);
  std::smatch m;
  BOOST_REQUIRE(std::regex_search(out, m, std::regex("Pages:\\s+(\\d+)")));
  return std::stoi(m[1]);
}

/// Every page rendered by pdftoppm has a grey-level variance above the floor.
void check_pdf_pages_not_blank(const fs::path& pdf, int pages) {
  const fs::path prefix = pdf.parent_path() / "page";
  BOOST_REQUIRE(run("pdftoppm -r 30 -gray -png '" + pdf.string() + "' '" + prefix.string() + "'").first == 0);
  int rendered = 0;
  for (const auto& e : fs::directory_iterator(pdf.parent_path())) {
    const std::string n = e.path().filename().string();
    if (n.rfind("page-", 0) != 0 || e.path().extension() != ".png") continue;
    ++rendered;
    const double var = png_variance(e.path());
    BOOST_TEST_INFO(n);
    BOOST_TEST(var > 20.0);
    fs::remove(e.path());
  }
  BOOST_TEST(rendered == pages);
}

std::string chromium(const fs::path& html, const std::string& args) {
  const fs::path profile = html.parent_path() / ("chromium-profile-" + std::to_string(std::rand()));
  const std::string cmd = "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
                          "--no-first-run --disable-dev-shm-usage --user-data-dir='" + profile.string() + "' " + args +
                          " 'file://" + fs::absolute(html).string() + "'";
  auto [rc, out] = run(cmd);
  fs::remove_all(profile);
  BOOST_REQUIRE_MESSAGE(rc == 0, "chromium failed: " << cmd);
  return out;
}

/// The HTML in headless Chromium: the inline script's record of each figure's size, and a screenshot.
void check_html_in_browser(const fs::path& html, std::size_t figures) {
  const std::string dom = chromium(html, "--dump-dom");
  std::smatch m;
  BOOST_REQUIRE_MESSAGE(std::regex_search(dom, m, std::regex("FIGURES (\\d+)([^<]*)<")), "no figure sizes in the DOM");
  BOOST_TEST(std::stoul(m[1]) == figures);
  const std::string sizes = m[2];
  std::regex one("([\\w-]+)=(\\d+)x(\\d+)");
  std::size_t seen = 0;
  for (auto it = std::sregex_iterator(sizes.begin(), sizes.end(), one); it != std::sregex_iterator(); ++it) {
    ++seen;
    BOOST_TEST_INFO((*it)[1]);
    BOOST_TEST(std::stoi((*it)[2]) > 100);
    BOOST_TEST(std::stoi((*it)[3]) > 50);
  }
  BOOST_TEST(seen == figures);
  const fs::path shot = html.parent_path() / "screenshot.png";
  chromium(html, "--hide-scrollbars --window-size=1200,2400 --screenshot='" + shot.string() + "'");
  BOOST_REQUIRE(fs::exists(shot));
  BOOST_TEST(png_variance(shot) > 20.0);
  fs::remove(shot);
}

}  // namespace

BOOST_AUTO_TEST_CASE(thesis_report_html_and_pdf) {
  BOOST_REQUIRE_MESSAGE(have("pdfinfo") && have("pdftoppm") && have("chromium"),
                        "the report test needs poppler-utils and chromium (scripts/install-deps.sh)");
  const fs::path dir = fresh_dir("thesis");
  write_plan_and_verify(dir);
  const auto t0 = std::chrono::steady_clock::now();
  const ReportResult r = write_report(dir);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BOOST_TEST_MESSAGE("thesis report: " << seconds << " s, HTML " << r.html_bytes << " bytes, " << r.pdf_pages
                                        << " PDF pages, " << r.figures.size() << " figures");
  BOOST_TEST(seconds <= 10.0);
  BOOST_TEST(r.has_verification);
  BOOST_TEST(r.passed);
  BOOST_TEST(fs::file_size(r.html) == r.html_bytes);
  BOOST_TEST(r.html_bytes < 5u * 1024 * 1024);
  for (const char* id : {"top-view", "side-views", "time-horizontal", "time-vertical", "leg-forces", "view-3d",
                         "heatmap-G", "heatmap-T", "heatmap-inverse", "heatmap-U", "ode-error", "solvers"})
    BOOST_TEST((std::find(r.figures.begin(), r.figures.end(), id) != r.figures.end()), id);
  for (const char* id : {"parameters", "plan-summary", "verify-summary", "continuity", "conditions", "feasibility",
                         "solver-table"})
    BOOST_TEST((std::find(r.tables.begin(), r.tables.end(), id) != r.tables.end()), id);
  const std::string html = slurp(r.html);
  BOOST_TEST(html.find("Verification: PASS") != std::string::npos);
  BOOST_TEST(html.find(report_version()) != std::string::npos);
  BOOST_TEST(html.find("<script src") == std::string::npos);  // no external assets
  BOOST_TEST(html.find("src=\"http") == std::string::npos);
  BOOST_TEST(html.find("href=\"http") == std::string::npos);
  BOOST_TEST(html.find("url(http") == std::string::npos);
  // No temporary files are left behind.
  for (const auto& e : fs::directory_iterator(dir)) BOOST_TEST(e.path().filename().string().rfind(".report", 0) != 0);
  // The PDF: one page per figure plus the header and table pages; all readable and none blank.
  BOOST_TEST(r.pdf_pages > static_cast<int>(r.figures.size()));
  BOOST_TEST(pdf_pages(r.pdf) == r.pdf_pages);
  check_pdf_pages_not_blank(r.pdf, r.pdf_pages);
  check_html_in_browser(r.html, r.figures.size());
}

BOOST_AUTO_TEST_CASE(failing_verification_says_fail_at_the_top) {
  BOOST_REQUIRE(have("pdftotext"));
  const fs::path dir = fresh_dir("fail");
  write_plan_and_verify(dir, true, false);
  const ReportResult r = write_report(dir);
  BOOST_TEST(!r.passed);
  const std::string html = slurp(r.html);
  const auto fail = html.find("Verification: FAIL");
  BOOST_TEST(fail != std::string::npos);
  BOOST_TEST(fail < html.find("<figure"));
  BOOST_TEST(html.find("<tr class=\"fail\">") != std::string::npos);
  const auto [rc, first_page] = run("pdftotext -f 1 -l 1 '" + r.pdf.string() + "' -");
  BOOST_TEST(rc == 0);
  BOOST_TEST(first_page.find("Verification: FAIL") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(verify_only_directory_replans_the_recorded_scenario) {
  const fs::path dir = fresh_dir("verify-only");
  write_plan_and_verify(dir, false);
  const ReportResult r = write_report(dir);
  BOOST_TEST(r.passed);
  BOOST_TEST((std::find(r.figures.begin(), r.figures.end(), "top-view") != r.figures.end()));
  BOOST_TEST((std::find(r.figures.begin(), r.figures.end(), "heatmap-U") != r.figures.end()));
  BOOST_TEST(pdf_pages(r.pdf) == r.pdf_pages);
}

BOOST_AUTO_TEST_CASE(scaling_study_is_drawn_on_log_log_axes) {
  const fs::path dir = fresh_dir("scaling");
  ScalingOptions o;
  o.sequences = {1, 5, 21};
  o.methods = {ScalingMethod::klu, ScalingMethod::sparse_lu};
  o.min_repeats = 1;
  o.max_repeats = 1;
  o.min_seconds = 0.0;
  const ScalingStudy study = run_scaling_study(o);
  write_files_atomically({{dir / "scaling.csv", [&](std::ostream& s) { write_scaling_csv(study, s); }},
                          {dir / "scaling.json", [&](std::ostream& s) { s << scaling_json(study).dump(2); }}});
  const ReportResult r = write_report(dir);
  BOOST_TEST(!r.has_verification);
  BOOST_REQUIRE(r.figures.size() == 1u);
  BOOST_TEST(r.figures[0] == "scaling");
  BOOST_TEST(slurp(r.html).find("not verified") != std::string::npos);
  BOOST_TEST(pdf_pages(r.pdf) == r.pdf_pages);
}

BOOST_AUTO_TEST_CASE(bad_input_writes_nothing) {
  const fs::path dir = fresh_dir("empty");
  BOOST_CHECK_THROW((void)write_report(dir), ReportInputError);
  BOOST_CHECK_THROW((void)write_report(dir / "missing"), ReportInputError);
  std::ofstream(dir / "plan.json") << "{not json";
  BOOST_CHECK_THROW((void)write_report(dir), ReportInputError);
  BOOST_TEST(!fs::exists(dir / "report.html"));
  BOOST_TEST(!fs::exists(dir / "report.pdf"));
  fs::remove(dir / "plan.json");
  ReportOptions o;
  o.scenario = dir / "nope.yaml";
  std::ofstream(dir / "verify.json") << "{}";
  BOOST_CHECK_THROW((void)write_report(dir, o), ReportInputError);
  BOOST_TEST(!fs::exists(dir / "report.html"));
}
