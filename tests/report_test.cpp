// Reports (issue 6): walkrun::write_report on the thesis scenario's plan and verification, checked the way a
// reader sees them — pdfinfo reads the PDF with the expected page count, pdftoppm renders every page and no page
// is blank, headless Chromium loads the HTML, every figure has a non-zero size and the screenshot is not blank —
// plus a failing verification (FAIL at the top), a verify-only directory, a scaling study and bad input; and
// the simulation section from synthetic sim.csv/sim.json files (as `walkrun simulate` will write them): its
// figures, tracking table against the thesis anchors, snapshots inline, a fall in the header, and errors that
// name the file and the field.
#include <png.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <regex>
#include <sstream>
#include <string>

#include "walkrun/io/plan_writer.h"
#include "walkrun/io/provenance_json.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/reports/report.h"
#include "walkrun/sim/robustness.h"
#include "walkrun/verify/scaling.h"
#include "walkrun/verify/verify.h"

#include "../reports/report_data.h"  // private to walkrun::reports: phases_as_run, the simulation figures' shading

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

/// The pixels of a PNG in libpng's simplified `format` (PNG_FORMAT_GRAY: one byte each, PNG_FORMAT_RGB: three).
std::vector<unsigned char> png_pixels(const fs::path& file, png_uint_32 format) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  BOOST_REQUIRE_MESSAGE(png_image_begin_read_from_file(&img, file.c_str()) != 0, "cannot read " << file);
  img.format = format;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  BOOST_REQUIRE(png_image_finish_read(&img, nullptr, px.data(), 0, nullptr) != 0);
  return px;
}

/// Grey-level variance (0–255²) of a PNG: ≈ 0 for a blank page.
double png_variance(const fs::path& file) {
  const std::vector<unsigned char> px = png_pixels(file, PNG_FORMAT_GRAY);
  double sum = 0, sum2 = 0;
  for (unsigned char v : px) sum += v, sum2 += double(v) * v;
  const double n = static_cast<double>(px.size());
  return sum2 / n - (sum / n) * (sum / n);
}

/// plan + verify of the thesis scenario written as `walkrun plan` and `walkrun verify` write them, with the
/// scenario recorded.
void write_plan_and_verify(const fs::path& dir, bool plan_files = true, bool passed = true, bool verify = true) {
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
  if (!verify) return;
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

/// The HTML in headless Chromium: the inline script's record of each figure's and snapshot's size, and a
/// screenshot.
void check_html_in_browser(const fs::path& html, std::size_t figures, std::size_t images = 0) {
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
  BOOST_REQUIRE_MESSAGE(std::regex_search(dom, m, std::regex("IMAGES (\\d+)([^<]*)<")), "no image sizes in the DOM");
  BOOST_TEST(std::stoul(m[1]) == images);
  const std::string isizes = m[2];
  std::regex img("(image\\d+)=(\\d+)x(\\d+)(-broken)?");
  std::size_t iseen = 0;
  for (auto it = std::sregex_iterator(isizes.begin(), isizes.end(), img); it != std::sregex_iterator(); ++it) {
    ++iseen;
    BOOST_TEST_INFO((*it)[1]);
    BOOST_TEST(std::stoi((*it)[2]) > 100);
    BOOST_TEST(std::stoi((*it)[3]) > 10);
    BOOST_TEST(!(*it)[4].matched);
  }
  BOOST_TEST(iseen == images);
  const fs::path shot = html.parent_path() / "screenshot.png";
  chromium(html, "--hide-scrollbars --window-size=1200,2400 --screenshot='" + shot.string() + "'");
  BOOST_REQUIRE(fs::exists(shot));
  BOOST_TEST(png_variance(shot) > 20.0);
  fs::remove(shot);
}

// ---------------------------------------------------------------------------------------------------------
// Synthetic simulation output (the format of docs/formats.md, "DIR/sim.csv, DIR/sim.json")

constexpr double kPi = 3.14159265358979323846;

/// 25 made-up joint names: a waist, two legs and two arms of six.
std::vector<std::string> sim_joints() {
  std::vector<std::string> j{"waist_q"};
  for (const char* part : {"left_leg", "right_leg", "left_arm", "right_arm"})
    for (int k = 1; k <= 6; ++k) j.push_back(std::string(part) + "_q" + std::to_string(k));
  return j;
}

struct SimSpec {
  double seconds = 10.0;
  bool fell = false;
  std::vector<std::string> snapshots;
};

/// Writes DIR/sim.csv (one row per 1 ms tick, formulas of t) and DIR/sim.json; returns the JSON.
nlohmann::json write_sim(const fs::path& dir, const SimSpec& spec) {
  const auto joints = sim_joints();
  const long ticks = std::lround(spec.seconds * 1000.0);
  {
    std::ofstream o(dir / "sim.csv");
    o << "t,ref_com_x,ref_com_y,ref_com_z,sim_com_x,sim_com_y,sim_com_z,ref_dcm_x,ref_dcm_y,ref_dcm_z,sim_dcm_x,"
         "sim_dcm_y,sim_dcm_z,ref_vrp_x,ref_vrp_y,ref_vrp_z,des_vrp_x,des_vrp_y,des_vrp_z,lfoot_fx,lfoot_fy,lfoot_fz,"
         "rfoot_fx,rfoot_fy,rfoot_fz";
    for (const auto& j : joints) o << ",tau_" << j;
    o << '\n';
    char buf[64];
    for (long k = 0; k < ticks; ++k) {
      const double t = 0.001 * static_cast<double>(k), w = 2 * kPi / 1.4;
      const double com[3] = {0.3 * t, 0.05 * std::sin(w * t), 0.85 + 0.01 * std::sin(2 * w * t)};
      const double dcm[3] = {com[0] + 0.1, com[1] + 0.03 * std::cos(w * t), com[2]};
      const double vrp[3] = {dcm[0] - 0.05, dcm[1] + 0.04 * std::cos(w * t), dcm[2] + 0.02 * std::sin(w * t)};
      const double row[24] = {
          com[0], com[1], com[2],
          com[0] + 0.004 * std::sin(5 * t), com[1] + 0.002 * std::sin(7 * t + 1), com[2] + 0.008 * std::sin(3 * t + 2),
          dcm[0], dcm[1], dcm[2],
          dcm[0] + 0.006 * std::sin(4 * t), dcm[1] + 0.003 * std::sin(6 * t), dcm[2] + 0.01 * std::sin(2 * t),
          vrp[0], vrp[1], vrp[2],
          vrp[0] + 0.012 * std::sin(9 * t), vrp[1] + 0.006 * std::sin(11 * t), vrp[2] + 0.02 * std::sin(5 * t),
          20 * std::sin(w * t), 15 * std::cos(w * t), 400 * (1 + std::sin(w * t)),
          -20 * std::sin(w * t), -15 * std::cos(w * t), 400 * (1 - std::sin(w * t))};
      std::snprintf(buf, sizeof buf, "%.3f", t);
      o << buf;
      for (std::size_t c = 0; c < 24; ++c) {
        // A few ticks without a command (a failed QP): the desired VRP is NaN, as %g writes it.
        const bool no_command = k >= 2000 && k < 2005 && (c == 15 || c == 16);
        std::snprintf(buf, sizeof buf, ",%.6g", no_command ? (c == 15 ? NAN : -NAN) : row[c]);
        o << buf;
      }
      for (std::size_t j = 0; j < joints.size(); ++j) {
        const double jj = static_cast<double>(j);
        std::snprintf(buf, sizeof buf, ",%.5g", (10 + 5 * jj) * std::sin(2 * kPi * (0.5 + 0.1 * jj) * t + jj));
        o << buf;
      }
      o << '\n';
    }
    o << provenance_comment(current_provenance(scenario_content_hash(load_scenario(kThesis)))) << '\n';
  }
  nlohmann::json j = {{"scenario", fs::absolute(kThesis).string()},
                      {"robot", "sim/models/toro.urdf"},
                      {"duration_s", spec.seconds},
                      {"ticks", ticks},
                      {"rms_mm", {{"dcm", {5.137, 2.412, 13.05}}, {"com", {4.2, 1.95, 9.81}}, {"vrp", {11.7, 6.02, 22.3}}}},
                      {"max_mm", {{"dcm", {9.91, 4.44, 21.5}}, {"com", {7.77, 3.31, 16.2}}, {"vrp", {25.25, 12.5, 41.0}}}},
                      {"fell", spec.fell},
                      {"fell_at", spec.fell ? nlohmann::json(4.25) : nlohmann::json(nullptr)},
                      {"fall_reason", spec.fell ? "left foot slipped" : ""},
                      {"realtime_factor", 3.1},
                      {"wall_s", spec.seconds / 3.1},
                      {"simulated_s", spec.seconds},
                      {"qp", {{"median_us", 37.5}, {"p99_us", 88.25}, {"max_us", 161.0}, {"failures", 0}}},
                      {"tick_us", {{"median", 212.5}, {"p99", 401.75}}},
                      {"snapshots", spec.snapshots},
                      {"animation", "side.mp4"},
                      {"control", "replan_step_adjust"},
                      {"replans", {{"count", 37}, {"failures", 0}}},
                      {"early_touchdowns", 1},
                      {"step_adjustments", nlohmann::json::array({{{"t", 3.77}, {"sequence", 1}, {"footstep", 1},
                                                                    {"shift_m", {0.01, -0.1}}, {"clamped", false}}})},
                      {"pushes", nlohmann::json::array({{{"t", 3.757}, {"duration_s", 0.1}, {"force_n", {0.0, -311.0, 0.0}}}})},
                      {"disturbances", {{"mass_error", 0.05}, {"floor_errors", nlohmann::json::array({{{"footstep", 6}, {"dz_m", 0.02}}})},
                                        {"delay_s", 0.002}}}};
  for (std::size_t k = 0; k < joints.size(); ++k) {
    j["peak_torque"][joints[k]] = 10.0 + 5.0 * static_cast<double>(k);
    j["torque_limit"][joints[k]] = 180.0;
  }
  j["peak_torque"]["left_leg_q4"] = 191.5;  // above its limit
  j["provenance"] = provenance_json(current_provenance(scenario_content_hash(load_scenario(kThesis))));
  std::ofstream(dir / "sim.json") << j.dump(2);
  return j;
}

/// A fresh DIR named `name` with plan.json, verify.json and a 1 s simulation of the fixture (write_sim); returns the
/// directory and its sim.json.
std::pair<fs::path, nlohmann::json> one_second_run(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  write_plan_and_verify(dir, true, true, false);
  SimSpec spec;
  spec.seconds = 1.0;
  nlohmann::json sim = write_sim(dir, spec);
  return {dir, std::move(sim)};
}

/// A w × h RGB PNG: a smooth gradient, or deterministic noise (which does not compress).
void write_test_png(const fs::path& file, int w, int h, bool noise) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  unsigned x = 12345;
  for (std::size_t i = 0; i < px.size(); ++i) {
    x = x * 1103515245u + 12345u;
    const std::size_t pixel = i / 3, col = pixel % static_cast<std::size_t>(w);
    px[i] = noise ? static_cast<unsigned char>(x >> 24) : static_cast<unsigned char>(255 * col / static_cast<std::size_t>(w));
  }
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(w);
  img.height = static_cast<png_uint_32>(h);
  img.format = PNG_FORMAT_RGB;
  fs::create_directories(file.parent_path());
  BOOST_REQUIRE(png_image_write_to_file(&img, file.c_str(), 0, px.data(), 0, nullptr) != 0);
}

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

/// write_report's ReportInputError for DIR, which must name every one of `parts`; nothing is written.
void expect_input_error(const fs::path& dir, const std::vector<std::string>& parts) {
  try {
    (void)write_report(dir);
    BOOST_ERROR("no error; expected one naming " << parts.front());
  } catch (const ReportInputError& e) {
    const std::string what = e.what();
    BOOST_TEST_MESSAGE("error: " << what);
    const std::invalid_argument* base = &e;  // the CLI maps std::invalid_argument to exit status 2
    BOOST_TEST(base != nullptr);
    for (const auto& p : parts) BOOST_TEST(what.find(p) != std::string::npos, "'" << p << "' in: " << what);
  }
  BOOST_TEST(!fs::exists(dir / "report.html"));
  BOOST_TEST(!fs::exists(dir / "report.pdf"));
}


/// Red pixels of an RGB pixel: r − max(g, b) ≥ 80. The PDF's failed rows are PLplot colour 15, rgb(200, 0, 0), whose
/// anti-aliased blend with white at coverage a has r − g = r − b = 200·a, so every pixel at least 40 % covered counts;
/// black and grey text (r = g = b) and white never do. (The replan curves' rgb(214, 39, 40) counts likewise.)
bool is_red(int r, int g, int b) { return r >= std::max(g, b) + 80; }

/// The pixels of the PDF page that holds `title` (rendered at 100 dpi) for which `colour(r, g, b)` holds, or fails
/// when no page holds it.
std::size_t pixels_on_page_with(const fs::path& pdf, const std::string& title,
                                const std::function<bool(int, int, int)>& colour) {
  for (int page = 1; page <= pdf_pages(pdf); ++page) {
    const std::string n = std::to_string(page);
    const auto [rc, text] = run("pdftotext -f " + n + " -l " + n + " '" + pdf.string() + "' -");
    BOOST_REQUIRE(rc == 0);
    if (text.find(title) == std::string::npos) continue;
    const fs::path png = pdf.parent_path() / "colour-page";
    BOOST_REQUIRE(run("pdftoppm -f " + n + " -l " + n + " -singlefile -png -r 100 '" + pdf.string() + "' '" +
                      png.string() + "'").first == 0);
    const std::vector<unsigned char> px = png_pixels(png.string() + ".png", PNG_FORMAT_RGB);
    fs::remove(png.string() + ".png");
    std::size_t count = 0;
    for (std::size_t i = 0; i + 2 < px.size(); i += 3) count += colour(px[i], px[i + 1], px[i + 2]);
    return count;
  }
  BOOST_ERROR("no page of " << pdf << " holds '" << title << "'");
  return 0;
}

std::size_t red_pixels_on_page_with(const fs::path& pdf, const std::string& title) {
  return pixels_on_page_with(pdf, title, is_red);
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
  // Without sim.csv and sim.json there is no simulation section.
  BOOST_TEST(!r.has_simulation);
  BOOST_TEST(html.find("id=\"sec-Simulation\"") == std::string::npos);
  BOOST_TEST(html.find("Simulation:") == std::string::npos);
  for (const auto& id : r.figures) BOOST_TEST(id.rfind("sim-", 0) != 0, id);
  for (const auto& id : r.tables) BOOST_TEST(id.rfind("sim-", 0) != 0, id);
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

BOOST_AUTO_TEST_CASE(a_non_finite_figure_fails_the_report_instead_of_aborting_it) {
  // verify.json writes a non-finite figure (an ∞ from a failed check) as null; the report read it as a number and
  // aborted with exit 3 (found in review: a failing GiNaC check). It must report FAIL and draw the rest.
  const fs::path dir = fresh_dir("null-figure");
  write_plan_and_verify(dir, true, true);
  nlohmann::json v = nlohmann::json::parse(std::ifstream(dir / "verify.json"));
  v["passed"] = false;
  v["symbolic"][0]["max_relative_error"] = nullptr;
  v["symbolic"][0]["passed"] = false;
  v["ode"]["phases"][0]["com_m"] = nullptr;
  v["failures"] = {"symbolic " + v["symbolic"][0]["name"].get<std::string>()};
  std::ofstream(dir / "verify.json") << v.dump(2);
  const ReportResult r = write_report(dir);
  BOOST_TEST(!r.passed);
  BOOST_TEST(slurp(r.html).find("Verification: FAIL") != std::string::npos);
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

BOOST_AUTO_TEST_CASE(simulation_section_html_and_pdf) {
  BOOST_REQUIRE(have("pdfinfo") && have("pdftoppm") && have("pdftotext") && have("chromium"));
  const fs::path dir = fresh_dir("sim");
  write_plan_and_verify(dir, true, true, false);
  write_test_png(dir / "snapshots" / "walk_to_run.png", 900, 200, false);   // inlined as it is
  write_test_png(dir / "snapshots" / "run_to_walk.png", 3000, 700, true);   // downsampled
  std::ofstream(dir / "snapshots" / "broken.png") << "not a PNG";
  for (int i = 0; i < 3; ++i) write_test_png(dir / "frames" / ("frame_000" + std::to_string(i) + ".png"), 64, 48, false);
  SimSpec spec;
  spec.snapshots = {"snapshots/walk_to_run.png", "snapshots/run_to_walk.png", "snapshots/missing.png", "snapshots/broken.png"};
  write_sim(dir, spec);
  const auto t0 = std::chrono::steady_clock::now();
  const ReportResult r = write_report(dir);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BOOST_TEST_MESSAGE("thesis plan + 10 s, 25-joint simulation: " << seconds << " s, HTML " << r.html_bytes << " bytes, "
                                                                  << r.pdf_pages << " PDF pages, " << r.figures.size()
                                                                  << " figures, " << r.snapshots_embedded << " snapshots inline");
  BOOST_TEST(seconds <= 10.0);
  BOOST_TEST(r.has_simulation);
  BOOST_TEST(!r.fell);
  BOOST_TEST(r.passed);
  BOOST_TEST(r.html_bytes < 5u * 1024 * 1024);
  BOOST_TEST(fs::file_size(r.html) == r.html_bytes);
  for (const char* id : {"sim-dcm", "sim-com", "sim-errors", "sim-contact-forces", "sim-leg-torques", "sim-peak-torques"})
    BOOST_TEST(has(r.figures, id), id);
  for (const char* id : {"sim-summary", "sim-tracking", "sim-torques", "sim-timing", "sim-snapshots"})
    BOOST_TEST(has(r.tables, id), id);
  BOOST_TEST(r.snapshots_embedded == 2u);

  const std::string html = slurp(r.html);
  // The header says PASS for the simulation; the section opens with the statement, before its figures.
  const auto header_sim = html.find("Simulation: PASS — the robot did not fall");
  BOOST_TEST(header_sim < html.find("<figure"));
  const auto sec = html.find("<h2 id=\"sec-Simulation\">");
  BOOST_REQUIRE(sec != std::string::npos);
  const auto outcome = html.find("PASS: the robot did not fall (10.000 s simulated, 10000 control ticks)");
  BOOST_TEST(outcome > sec);
  BOOST_TEST(outcome < html.find("<figure id=\"sim-dcm\""));
  BOOST_TEST(html.find("7 of 9 RMS tracking errors are within") != std::string::npos);
  BOOST_TEST(html.find("<td>wall time (wall_s)</td><td>3.226 s</td>") != std::string::npos);
  // The tracking table holds sim.json's numbers beside the thesis anchors.
  for (const char* row : {"<tr class=\"pass\"><td>DCM</td><td>x</td><td>5.14</td><td>6.3</td><td>0.82</td><td>9.91</td><td>yes</td>",
                          "<tr class=\"pass\"><td>DCM</td><td>y</td><td>2.41</td><td>2.9</td>",
                          "<tr class=\"fail\"><td>DCM</td><td>z</td><td>13.05</td><td>12.1</td><td>1.08</td><td>21.50</td><td>no (above)</td>",
                          "<tr class=\"pass\"><td>CoM</td><td>x</td><td>4.20</td><td>4.8</td>",
                          "<tr class=\"pass\"><td>CoM</td><td>z</td><td>9.81</td><td>10.0</td>",
                          "<tr class=\"pass\"><td>VRP</td><td>x</td><td>11.70</td><td>12.6</td><td>0.93</td><td>25.25</td>",
                          "<tr class=\"fail\"><td>VRP</td><td>y</td><td>6.02</td><td>5.8</td>",
                          "<tr class=\"pass\"><td>VRP</td><td>z</td><td>22.30</td><td>24.1</td>"})
    BOOST_TEST(html.find(row) != std::string::npos, row);
  BOOST_TEST(html.find("<tr class=\"fail\"><td>left_leg_q4</td><td>191.5</td><td>180.0</td><td>1.06</td>") != std::string::npos);
  for (const char* cell : {"<td>37.5 µs</td>", "<td>88.2 µs</td>", "<td>161.0 µs</td>", "<td>212.5 µs</td>",
                           "<td>401.8 µs</td>", "<td>3.1</td>", "3 PNG files in frames/"})
    BOOST_TEST(html.find(cell) != std::string::npos, cell);
  // The control and the disturbances of sim.json (issue 18), and the push on the time axes: an orange band
  // (rgb(255, 127, 14)) on the DCM figure's page.
  for (const char* cell : {"<td>closed loop: replanning and step adjustment (the default)</td>", "<td>37; 1 footstep moves</td>",
                           "<td>t = 3.757 s for 0.1 s, (0, -311, 0) N</td>",
                           "<td>mass × 1.05, state read 2 ms late, footstep 6 floor +0.020 m</td>"})
    BOOST_TEST(html.find(cell) != std::string::npos, cell);
  const std::size_t orange = pixels_on_page_with(r.pdf, "Reference and simulated DCM with the desired VRP", [](int red, int g, int b) {
    return red > 220 && g > 90 && g < 160 && b < 60;
  });
  BOOST_TEST_MESSAGE("push band: " << orange << " orange pixels");
  // Three panels × a 0.1 s band (≈ 8 px wide at 100 dpi on a 10 s axis) × ≈ 100 px high: 5180 measured; the
  // legend's "push" box alone is ≈ 150 px, so a band not drawn fails this.
  BOOST_TEST(orange > 1000u);
  // Snapshots: two inline, the missing and the broken one named with the reason.
  BOOST_TEST(html.find("src=\"data:image/png;base64,") != std::string::npos);
  BOOST_TEST(html.find("<td>embedded</td>") != std::string::npos);
  BOOST_TEST(std::regex_search(html, std::regex("<td>embedded, downsampled to \\d+ × \\d+ px \\(\\d+ kB\\)</td>")));
  BOOST_TEST(html.find("skipped: not in the directory") != std::string::npos);
  BOOST_TEST(html.find("skipped: not a readable PNG") != std::string::npos);

  BOOST_TEST(pdf_pages(r.pdf) == r.pdf_pages);
  check_pdf_pages_not_blank(r.pdf, r.pdf_pages);
  const auto [rc, text] = run("pdftotext '" + r.pdf.string() + "' -");
  BOOST_TEST(rc == 0);
  for (const char* s : {"Simulation: PASS", "the robot did not fall", "Tracking errors against the thesis",
                        "snapshots/run_to_walk.png", "Leg joint torques"})
    BOOST_TEST(text.find(s) != std::string::npos, s);
  check_html_in_browser(r.html, r.figures.size(), 2);
}

BOOST_AUTO_TEST_CASE(a_retimed_runs_phases_are_shaded_where_the_run_kept_them) {
  // phases_as_run (the simulation figures' shading) against the planner. thesis.yaml with its second footstep's swing
  // landed 0.1 s earlier (step timing), then run 1's second stance lasting 0.2 s instead of 0.12 s (stance timing),
  // planned by make_plan, against the nominal plan's phases moved by the two retimes as sim.json records them: the
  // swing at its previous touchdown by touchdown − previous_touchdown, the stance at touchdown + old T_s by the
  // difference, each on the timeline the one before left. Equal to 1e-9 s: the same durations summed another way.
  using namespace walkrun;
  const Scenario sc = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  const auto phases_of = [](const Plan& p) {
    std::vector<report::PhaseInfo> v;
    for (const PlanPhase& ph : p.phases()) v.push_back({ph.t0, ph.t1, ph.gait, ph.kind, {}, {}});
    return v;
  };
  const Plan nominal = make_plan(sc);
  Scenario retimed = sc;
  retimed.sequences[0].footsteps[1].single_support = sc.walking.single_support - 0.1;
  const Plan swing_retimed = make_plan(retimed);
  const std::size_t stance_footstep = sc.sequences[0].footsteps.size() + 1;  // sequence 1, footstep 1
  const double stance_touchdown = plan_touchdowns(swing_retimed)[stance_footstep].t;
  retimed.sequences[1].footsteps[1].stance = 0.2;
  const Plan both = make_plan(retimed);
  report::SimRun run;
  const double before = plan_touchdowns(nominal)[1].t, after = plan_touchdowns(swing_retimed)[1].t;
  run.phase_retimes = {{before, after - before}, {stance_touchdown + sc.running->stance, 0.2 - sc.running->stance}};
  const std::vector<report::PhaseInfo> got = report::phases_as_run(phases_of(nominal), run), want = phases_of(both);
  BOOST_TEST_REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    BOOST_TEST(std::abs(got[i].t0 - want[i].t0) < 1e-9, "phase " << i);
    BOOST_TEST(std::abs(got[i].t1 - want[i].t1) < 1e-9, "phase " << i);
  }
  BOOST_TEST(std::abs(got.back().t1 - nominal.duration() - (after - before) - (0.2 - sc.running->stance)) < 1e-9);
  // Without retimes: the plan's own phases.
  const std::vector<report::PhaseInfo> same = report::phases_as_run(phases_of(nominal), report::SimRun{});
  for (std::size_t i = 0; i < same.size(); ++i) BOOST_TEST(same[i].t1 == nominal.phases()[i].t1);
}

BOOST_AUTO_TEST_CASE(a_fall_fails_the_report_header) {
  BOOST_REQUIRE(have("pdftotext"));
  const fs::path dir = fresh_dir("sim-fell");
  write_plan_and_verify(dir);
  SimSpec spec;
  spec.seconds = 3.0;
  spec.fell = true;
  write_sim(dir, spec);
  const ReportResult r = write_report(dir);
  BOOST_TEST(r.has_verification);
  BOOST_TEST(r.fell);
  BOOST_TEST(!r.passed);
  const std::string html = slurp(r.html);
  const auto first_figure = html.find("<figure");
  BOOST_TEST(html.find("Verification: PASS") < first_figure);
  BOOST_TEST(html.find("<div class=\"verdict FAIL\" id=\"sim-verdict\">Simulation: FAIL — the robot fell at 4.250 s "
                       "(left foot slipped)") < first_figure);
  BOOST_TEST(html.find("<li>simulation: the robot fell at 4.250 s (left foot slipped)</li>") < first_figure);
  BOOST_TEST(html.find("<p class=\"note FAIL\" id=\"sim-outcome\">FAIL: the robot fell at 4.250 s") != std::string::npos);
  const auto [rc, first_page] = run("pdftotext -f 1 -l 1 '" + r.pdf.string() + "' -");
  BOOST_TEST(rc == 0);
  BOOST_TEST(first_page.find("Simulation: FAIL") != std::string::npos);
  BOOST_TEST(first_page.find("failed: simulation: the robot fell at 4.250 s") != std::string::npos);

  // A robot that fell while settling: sim.csv has its header only; the section has its tables, no time series.
  const fs::path settle = fresh_dir("sim-fell-settling");
  write_plan_and_verify(settle, true, true, false);
  spec.seconds = 0.0;
  write_sim(settle, spec);
  const ReportResult r2 = write_report(settle);
  BOOST_TEST(r2.fell);
  BOOST_TEST(!r2.passed);
  BOOST_TEST(!has(r2.figures, "sim-dcm"));
  BOOST_TEST(has(r2.figures, "sim-peak-torques"));
  BOOST_TEST(has(r2.tables, "sim-tracking"));
  const std::string html2 = slurp(r2.html);
  BOOST_TEST(html2.find("Simulation: FAIL — the robot fell at 4.250 s") != std::string::npos);
  BOOST_TEST(html2.find("sim.csv has no rows") != std::string::npos);
  BOOST_TEST(pdf_pages(r2.pdf) == r2.pdf_pages);
}

BOOST_AUTO_TEST_CASE(files_of_different_scenarios_or_builds_are_refused) {
  // A simulation of another scenario beside the thesis plan: refused, naming the files and their scenarios.
  auto [mixed, sim] = one_second_run("mixed");
  const Provenance walk = current_provenance(
      scenario_content_hash(load_scenario(fs::path(WALKRUN_SCENARIO_DIR) / "walk.yaml")));
  sim["provenance"] = provenance_json(walk);
  std::ofstream(mixed / "sim.json") << sim.dump(2);
  expect_input_error(mixed, {"sim.json: " + std::string("scenario ") + format_scenario_hash(walk.scenario_hash),
                             "plan.json: scenario", "trajectory.csv: scenario", "one scenario"});
  // Another walkrun build: refused likewise.
  const fs::path build = fresh_dir("other-build");
  write_plan_and_verify(build, true, true, false);
  nlohmann::json plan = nlohmann::json::parse(std::ifstream(build / "plan.json"));
  plan["provenance"]["revision"] = "0123abc";
  std::ofstream(build / "plan.json") << plan.dump(2);
  expect_input_error(build, {"plan.json: scenario", "(0123abc)", "one walkrun build"});
  // A file without a provenance record (a trajectory.csv cut before its last line): refused, naming it.
  const fs::path cut = fresh_dir("no-provenance");
  write_plan_and_verify(cut, true, true, false);
  {
    std::ifstream in(cut / "trajectory.csv");
    std::string text, line;
    while (std::getline(in, line))
      if (!line.starts_with('#')) text += line + '\n';
    in.close();
    std::ofstream(cut / "trajectory.csv") << text;
  }
  expect_input_error(cut, {(cut / "trajectory.csv").string(), "expected a provenance record"});
  // The scenario file changed after planning: the report does not re-plan it as if it were the same.
  const fs::path changed = fresh_dir("changed-scenario");
  const fs::path copy = changed / "thesis-copy.yaml";
  fs::copy_file(kThesis, copy);
  {
    const Plan p = make_plan(load_scenario(copy));
    nlohmann::json j = plan_json(p);
    j["scenario"] = fs::absolute(copy).string();
    write_files_atomically({{changed / "plan.json", [&](std::ostream& o) { o << j.dump(2); }}});
  }
  std::string yaml;
  {
    std::ifstream in(copy);
    yaml.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  yaml.replace(yaml.find("mass: 79.2"), 10, "mass: 80.0");
  std::ofstream(copy) << yaml;
  expect_input_error(changed, {copy.string(), "it changed since"});
}

BOOST_AUTO_TEST_CASE(simulation_only_directory_replans_the_recorded_scenario) {
  const fs::path dir = fresh_dir("sim-only");
  SimSpec spec;
  spec.seconds = 2.0;
  nlohmann::json j = write_sim(dir, spec);
  for (const char* key : {"snapshots", "animation", "tick_us", "torque_limit", "fall_reason", "fell_at"}) j.erase(key);
  std::ofstream(dir / "sim.json") << j.dump();  // the optional keys left out
  const ReportResult r = write_report(dir);
  BOOST_TEST(r.has_simulation);
  BOOST_TEST(!r.has_verification);
  BOOST_TEST(r.passed);
  BOOST_TEST(has(r.figures, "top-view"));  // re-planned from sim.json's scenario
  BOOST_TEST(has(r.figures, "sim-dcm"));
  BOOST_TEST(!has(r.tables, "sim-snapshots"));
  const std::string html = slurp(r.html);
  BOOST_TEST(html.find("tick_us not recorded") != std::string::npos);
  BOOST_TEST(html.find("no torque_limit recorded") != std::string::npos);
  BOOST_TEST(pdf_pages(r.pdf) == r.pdf_pages);
}

BOOST_AUTO_TEST_CASE(malformed_simulation_files_name_the_file_and_the_field) {
  const auto [dir, good] = one_second_run("sim-bad");
  const std::string good_csv = slurp(dir / "sim.csv");
  auto with_json = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = good;
    change(j);
    std::ofstream(dir / "sim.json") << j.dump();
  };
  const std::string json_file = (dir / "sim.json").string(), csv_file = (dir / "sim.csv").string();
  with_json([](nlohmann::json& j) { j.erase("rms_mm"); });
  expect_input_error(dir, {json_file + ": rms_mm.dcm: expected an array of 3 finite numbers", "got nothing"});
  with_json([](nlohmann::json& j) { j["rms_mm"]["vrp"] = {1.0, 2.0}; });
  expect_input_error(dir, {json_file + ": rms_mm.vrp: expected an array of 3", "got [1.0,2.0]"});
  with_json([](nlohmann::json& j) { j["max_mm"]["com"][1] = "x"; });
  expect_input_error(dir, {json_file + ": max_mm.com: expected", "got [7.77,\"x\",16.2]"});
  with_json([](nlohmann::json& j) { j["qp"]["failures"] = "none"; });
  expect_input_error(dir, {json_file + ": qp.failures: expected a whole number ≥ 0, got \"none\""});
  with_json([](nlohmann::json& j) { j["qp"].erase("p99_us"); });
  expect_input_error(dir, {json_file + ": qp.p99_us: expected a finite number ≥ 0, got nothing"});
  with_json([](nlohmann::json& j) { j["fell"] = "no"; });
  expect_input_error(dir, {json_file + ": fell: expected true or false, got \"no\""});
  with_json([](nlohmann::json& j) { j["peak_torque"]["left_leg_q1"] = "big"; });
  expect_input_error(dir, {json_file + ": peak_torque.left_leg_q1: expected a finite number (N m), got \"big\""});
  with_json([](nlohmann::json& j) { j["snapshots"] = "a.png"; });
  expect_input_error(dir, {json_file + ": snapshots: expected an array of PNG paths", "got \"a.png\""});
  with_json([](nlohmann::json& j) { j = nlohmann::json::array(); });
  expect_input_error(dir, {json_file + ": (top level): expected a JSON object, got []"});
  std::ofstream(dir / "sim.json") << "{\"scenario\": ";
  expect_input_error(dir, {json_file + ": not valid JSON"});
  with_json([](nlohmann::json&) {});

  auto with_csv = [&](const std::string& from, const std::string& to) {
    std::string c = good_csv;
    const auto p = c.find(from);
    BOOST_REQUIRE(p != std::string::npos);
    c.replace(p, from.size(), to);
    std::ofstream(dir / "sim.csv") << c;
  };
  with_csv("sim_dcm_y,", "");
  expect_input_error(dir, {csv_file + ": header: expected column 12 to be sim_dcm_y, got 'sim_dcm_z'"});
  with_csv(",rfoot_fz", "");
  expect_input_error(dir, {csv_file + ": header: expected column 25 to be rfoot_fz, got 'tau_waist_q'"});
  with_csv("tau_waist_q", "torque_waist_q");
  expect_input_error(dir, {csv_file + ": header: expected column 26 to be tau_<joint name>, got 'torque_waist_q'"});
  // q_ columns, when present, follow the tau_ ones joint by joint (50 columns, the first joint waist_q).
  with_csv("\n", ",q_wrong\n");
  expect_input_error(dir, {csv_file + ": header: expected column 51 to be q_waist_q, got 'q_wrong'"});
  with_csv("\n0.001,", "\n0.001,abc");
  expect_input_error(dir, {csv_file + ": line 3, column ref_com_x: expected a number, got 'abc0"});
  with_csv("\n0.001,", "\n0.001,1,");
  expect_input_error(dir, {csv_file + ": line 3: expected 50 fields (as the header), got 51"});
  std::ofstream(dir / "sim.csv") << "";
  expect_input_error(dir, {csv_file + ": header: expected the sim.csv header", "got an empty file"});
  fs::remove(dir / "sim.csv");
  expect_input_error(dir, {csv_file + ": cannot open file (expected sim.csv and sim.json together"});

  // The CLI maps the error to exit status 2 with the same message.
  const fs::path cli = WALKRUN_CLI;
  if (fs::exists(cli)) {
    const auto [rc, out] = run("('" + cli.string() + "' report '" + dir.string() + "' 2>&1)");
    BOOST_TEST(rc == 2);
    BOOST_TEST(out.find("error: " + csv_file + ": cannot open file") != std::string::npos, out);
  } else {
    BOOST_TEST_MESSAGE("walkrun not built: the CLI check is skipped");
  }
}


BOOST_AUTO_TEST_CASE(the_joint_range_table_marks_a_stop_above_its_torque_limit_and_without_stops_a_joint_past_its_range) {
  // sim.json's joint_range_rad and joint_stops as the simulation writes them, hand-made: waist_q within its range,
  // left_leg_q1 0.01 rad past its lower bound on a stop that carried 100 N m (the fixture's limit is 180: on its stop),
  // left_leg_q2 0.03 rad past its upper bound with 300 N m on the stop (above 180: red). Without stops the same
  // angles make both red, as past their ranges; a sim.json from before the ranges has no such table.
  const auto [dir, base] = one_second_run("sim-joint-ranges");
  const auto html_with = [&](bool stops) {
    nlohmann::json j = base;
    j["joint_range_rad"] = {{"waist_q", {{"min", -0.2}, {"max", 0.3}, {"lower", -0.8}, {"upper", 0.8}}},
                            {"left_leg_q1", {{"min", -0.51}, {"max", 0.2}, {"lower", -0.5}, {"upper", 0.5}}},
                            {"left_leg_q2", {{"min", 0.1}, {"max", 2.33}, {"lower", 0.0}, {"upper", 2.3}}}};
    j["joint_stops"] = {{"enabled", stops},
                        {"stiffness_Nm_per_rad", 1e4},
                        {"dissipation_s_per_rad", 1.0},
                        {"peak_torque_Nm", {{"waist_q", 0.0}, {"left_leg_q1", stops ? 100.0 : 0.0}, {"left_leg_q2", stops ? 300.0 : 0.0}}},
                        {"max", {{"Nm", stops ? 300.0 : 0.0}, {"joint", stops ? nlohmann::json("left_leg_q2") : nlohmann::json(nullptr)}}}};
    std::ofstream(dir / "sim.json") << j.dump();
    const ReportResult r = write_report(dir);
    BOOST_TEST(has(r.tables, "sim-joint-ranges"));
    return slurp(r.html);
  };
  const std::string with = html_with(true);
  BOOST_TEST(with.find("<tr class=\"pass\"><td>waist_q</td><td>-0.200</td><td>0.300</td><td>[-0.80, 0.80]</td><td>0</td>"
                       "<td>0.0</td><td>within</td>") != std::string::npos);
  BOOST_TEST(with.find("<tr class=\"pass\"><td>left_leg_q1</td><td>-0.510</td><td>0.200</td><td>[-0.50, 0.50]</td>"
                       "<td>0.01</td><td>100.0</td><td>on its stop</td>") != std::string::npos);
  BOOST_TEST(with.find("<tr class=\"fail\"><td>left_leg_q2</td><td>0.100</td><td>2.330</td><td>[0.00, 2.30]</td>"
                       "<td>0.03</td><td>300.0</td><td>stop above the torque limit</td>") != std::string::npos);
  const std::string without = html_with(false);
  BOOST_TEST(without.find("<tr class=\"fail\"><td>left_leg_q1</td><td>-0.510</td><td>0.200</td><td>[-0.50, 0.50]</td>"
                          "<td>0.01</td><td>– (no stops)</td><td>PAST THE RANGE</td>") != std::string::npos);
  BOOST_TEST(without.find("<tr class=\"pass\"><td>waist_q</td>") != std::string::npos);
  std::ofstream(dir / "sim.json") << base.dump();
  BOOST_TEST(!has(write_report(dir).tables, "sim-joint-ranges"));
}

BOOST_AUTO_TEST_CASE(torque_section_compares_with_human_gait_and_marks_joints_over_their_limit_red) {
  BOOST_REQUIRE(have("pdftotext") && have("pdftoppm"));
  const auto [dir, base] = one_second_run("sim-torques");
  // toro.urdf's leg joints (in sim.json only: the CSV keeps the fixture's names). left_knee 300 N m against a
  // 250 N m limit: ratio 1.20, red; right_knee 100 N m: 0.40. By gait, with m = 80 kg: knee walk max(90, 120)/80
  // = 1.50, run max(300, 200)/80 = 3.75 N m/kg, 1.50 × Heiderscheit's 2.5; hip_roll walk 60/80 = 0.75, run
  // max(152, 100)/80 = 1.90, 1.90/1.8 = 1.06. Every value is a ratio of exact decimals printed to 2 places.
  auto write_json = [&](double left_knee_peak, double left_leg_q4_peak) {
    nlohmann::json j = base;
    j["peak_torque"]["left_leg_q4"] = left_leg_q4_peak;
    j["peak_torque"]["left_knee"] = left_knee_peak;
    j["peak_torque"]["right_knee"] = 100.0;
    j["peak_torque"]["left_hip_roll"] = 152.0;
    j["peak_torque"]["right_hip_roll"] = 100.0;
    for (const char* k : {"left_knee", "right_knee"}) j["torque_limit"][k] = 250.0;
    for (const char* k : {"left_hip_roll", "right_hip_roll"}) j["torque_limit"][k] = 200.0;
    j["peak_torque_by_gait"] = {{"walk", {{"left_knee", 90.0}, {"right_knee", 120.0}, {"left_hip_roll", 60.0}}},
                                {"run", {{"left_knee", 300.0}, {"right_knee", 200.0}, {"left_hip_roll", 152.0},
                                         {"right_hip_roll", 100.0}}},
                                {"walk_ticks", 400},
                                {"run_ticks", 600}};
    j["robot_mass_kg"] = 80.0;
    std::ofstream(dir / "sim.json") << j.dump();
  };
  write_json(300.0, 191.5);
  const ReportResult r = write_report(dir);
  BOOST_TEST(has(r.tables, "sim-torques"));
  BOOST_TEST(has(r.tables, "sim-torques-human"));
  const std::string html = slurp(r.html);
  // Over its limit: the fail class, which the style sheet paints red; within: the pass class.
  BOOST_TEST(html.find("tr.fail td{background:#fde2e2;color:#900") != std::string::npos);
  BOOST_TEST(html.find("<tr class=\"fail\"><td>left_knee</td><td>300.0</td><td>250.0</td><td>1.20</td>") != std::string::npos);
  BOOST_TEST(html.find("<tr class=\"pass\"><td>right_knee</td><td>100.0</td><td>250.0</td><td>0.40</td>") != std::string::npos);
  // Every joint has its ratio: the fixture's waist at 10 N m of 180 N m.
  BOOST_TEST(html.find("<tr class=\"pass\"><td>waist_q</td><td>10.0</td><td>180.0</td><td>0.06</td>") != std::string::npos);
  // The comparison, left and right merged, beside the cited walking and running references.
  const auto human = html.find("<section class=\"table\" id=\"sim-torques-human\">");
  BOOST_REQUIRE(human != std::string::npos);
  const std::string section = html.substr(human, html.find("</section>", human) - human);
  // Walking: knee 1.50/0.54 = 2.78 (2.7778), hip_roll 0.75/0.58 = 1.29 (1.2931), Yamazaki & Tanino's male walking.
  BOOST_TEST(section.find("<tr><td>knee</td><td>1.50</td><td>3.75</td><td>knee extension (sagittal)</td><td>0.54</td>"
                          "<td>2.50</td><td>2.78</td><td>1.50</td><td>Yamazaki &amp; Tanino 2017; Heiderscheit et al. 2011, "
                          "Table 3</td></tr>") != std::string::npos,
             section);
  BOOST_TEST(section.find("<tr><td>hip_roll</td><td>0.75</td><td>1.90</td><td>hip abduction (frontal)</td><td>0.58</td>"
                          "<td>1.80</td><td>1.29</td><td>1.06</td>") != std::string::npos, section);
  BOOST_TEST(section.find("Yamazaki &amp; Tanino, J. Phys. Ther. Sci. 29(12):2160–2164, 2017") != std::string::npos);
  BOOST_TEST(section.find("Heiderscheit et al., Med. Sci. Sports Exerc. 43(2):296–302, 2011, Table 3") != std::string::npos);
  BOOST_TEST(section.find("m = 80 kg (the plan's robot mass)") != std::string::npos, section);
  BOOST_TEST(section.find("<td>left_knee</td>") == std::string::npos);  // merged, not per side
  const auto [rc, text] = run("pdftotext '" + r.pdf.string() + "' -");
  BOOST_TEST(rc == 0);
  for (const char* s : {"Peak leg torques per body mass against human gait", "ABOVE LIMIT", "Heiderscheit"})
    BOOST_TEST(text.find(s) != std::string::npos, s);
  // In the PDF the rows over their limit (left_knee, left_leg_q4) are red; with both within, the page has no red.
  const std::string title = "Peak joint torques against their limits";
  const std::size_t red = red_pixels_on_page_with(r.pdf, title);
  BOOST_TEST_MESSAGE("red pixels on the torque page: " << red);
  // Two red rows of ≈ 60 characters at 100 dpi: ≈ 2000 red pixels (2026 when written); 200, a tenth of that, is
  // far above the none that black and grey text give (the control below) and far below one row.
  BOOST_TEST(red > 200u);
  write_json(240.0, 170.0);
  const ReportResult within = write_report(dir);
  BOOST_TEST(slurp(within.html).find("ABOVE LIMIT") == std::string::npos);
  BOOST_TEST(red_pixels_on_page_with(within.pdf, title) == 0u);
}

namespace {

/// A cell of a robustness scan of `plan` as run_robustness_job() would leave it, with F* = `fstar_mg` m g (the
/// bisection's probes stand in as one survived and one fallen run).
RobustnessCell robustness_cell(const Plan& plan, std::size_t index, PushPhase phase, ControlMode mode, int k,
                               int directions, double fstar_mg) {
  const double weight = plan.constants().mass * plan.constants().gravity;
  RobustnessCell c;
  c.job = {index, phase, k, mode};
  c.instant = *push_instant(plan, phase);
  c.angle = c.job.angle(directions);
  c.world_angle = c.instant.heading + c.angle;
  c.label = direction_label(c.angle, c.instant.reference_foot);
  c.max_force = weight;
  c.tolerance = 0.02 * weight;
  c.duration = 0.1;
  c.stop_time = c.end_time = plan.duration() + 0.5;
  BisectionResult& b = c.bisection.result;
  b.largest_survived = fstar_mg * weight;
  b.smallest_fallen = (fstar_mg + 0.01) * weight;
  PushProbe survived, fell;
  survived.survived = true;
  survived.force = b.largest_survived;
  survived.max_stop_torque = 10.0 * static_cast<double>(index) + 5.0;  // N m, told apart by the job
  fell.force = *b.smallest_fallen;
  fell.fell_at = c.instant.time + 1.0;
  fell.fall_reason = "CoM below 60 % of its standing height";
  b.probes = {survived, fell};
  c.bisection.confirmed = true;
  return c;
}

}  // namespace

BOOST_AUTO_TEST_CASE(robustness_scan_is_drawn_as_one_polar_figure_per_phase_with_each_mode) {
  BOOST_REQUIRE(have("pdftotext") && have("pdftoppm") && have("chromium"));
  // robustness.json as walkrun robustness writes it (robustness_json(), the writer of the CLI), alone in DIR: the
  // report re-plans the scenario it records. Two phase classes × 4 directions × the default modes (open loop and
  // replan + step adjustment); F* rises with the direction index, the closed loop's curve 0.1 m g inside the open one; one cell survived the maximum, one fell
  // unpushed, one fell late.
  const fs::path dir = fresh_dir("robustness");
  const Scenario s = load_scenario(kThesis);
  const Plan plan = make_plan(s);
  const int directions = 4;
  RobustnessHeader h;
  h.scenario = kThesis.string();
  h.scenario_path = fs::absolute(kThesis).string();
  h.robot = "toro.urdf";
  h.scenario_hash = scenario_content_hash(s);
  h.mass = plan.constants().mass;
  h.gravity = plan.constants().gravity;
  h.plan_duration = plan.duration();
  h.hold = 0.5;
  h.options.phases = {PushPhase::walk_single_support, PushPhase::run_flight};
  h.options.directions = directions;
  h.max_force = h.mass * h.gravity;
  h.tolerance = 0.02 * h.max_force;
  h.instants = {*push_instant(plan, PushPhase::walk_single_support), *push_instant(plan, PushPhase::run_flight)};
  h.processes = 2;
  h.wall_seconds = 123.0;
  std::vector<nlohmann::json> cells;
  for (const RobustnessJob& job : robustness_jobs(h.options)) {
    RobustnessCell c = robustness_cell(plan, job.index, job.phase, job.mode, job.direction, directions,
                                       (job.mode == ControlMode::open_loop ? 0.3 : 0.2) + 0.1 * job.direction);
    if (job.index == 0) c.bisection.result = {h.max_force, std::nullopt, true, false, c.bisection.result.probes};
    if (job.index == 1) c.bisection.late_fall = true;
    if (job.index == 14) c.bisection.result = {0.0, 0.0, false, true, c.bisection.result.probes};
    cells.push_back(robustness_cell_json(c, h.mass * h.gravity));
  }
  std::ofstream(dir / "robustness.json") << robustness_json(h, cells).dump(2);

  const ReportResult r = write_report(dir);
  for (const char* id : {"robustness-walk_single_support", "robustness-run_flight"}) BOOST_TEST(has(r.figures, id), id);
  BOOST_TEST(has(r.figures, "top-view"));  // re-planned from robustness.json's scenario
  BOOST_TEST(has(r.tables, "robustness"));
  const std::string html = slurp(r.html);
  BOOST_TEST(html.find("<h2 id=\"sec-Robustness\">") != std::string::npos);
  BOOST_TEST(html.find("16 cells (2 phase classes × 4 directions × 2 modes), 32 simulations in 123 s on 2 processes") !=
             std::string::npos);
  // The table: one row per phase and direction, one column per mode (m g), with the flags. The reference feet:
  // thesis.yaml's second walking single support stands on the right foot, the flight after the second stance lands on
  // the right foot.
  const auto at = [](double t) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(3) << t;
    return "<td>" + o.str() + "</td>";
  };
  const std::string ss = "<td>walk_single_support</td>" + at(h.instants[0].time), fl = "<td>run_flight</td>" + at(h.instants[1].time);
  for (const std::string& row :
       {ss + "<td>right</td><td>0</td><td>forward</td><td>≥ 1.00</td><td>0.20</td>",
        ss + "<td>right</td><td>90</td><td>inward</td><td>0.40 (late)</td><td>0.30</td>",
        ss + "<td>right</td><td>270</td><td>outward</td><td>0.60</td><td>0.50</td>",
        fl + "<td>right</td><td>180</td><td>backward</td><td>0.50</td><td>falls unpushed</td>"})
    BOOST_TEST(html.find(row) != std::string::npos, row);
  // The stop torques of F*'s runs: job k's survived probe carried 10 k + 5 N m (jobs 2 and 6 are the single support's
  // 180° cells, open and step-adjust); – where F* is the maximum, whose run the cell's probes do not hold (job 0),
  // and where even the unpushed run fell (job 14).
  BOOST_TEST(has(r.tables, "robustness-stops"));
  for (const std::string& row :
       {ss + "<td>right</td><td>180</td><td>backward</td><td>25</td><td>65</td>",
        ss + "<td>right</td><td>0</td><td>forward</td><td>–</td><td>45</td>",
        fl + "<td>right</td><td>180</td><td>backward</td><td>105</td><td>–</td>"})
    BOOST_TEST(html.find(row) != std::string::npos, row);
  BOOST_TEST(html.find("it does not bound the stops") != std::string::npos);
  // The figure's page has the open-loop (blue, rgb(31, 119, 180)) and the step-adjust (green, rgb(44, 160, 44))
  // curves, and no replan-alone (red) one.
  const std::string title = "Largest survived push, walk_single_support";
  const std::size_t blue = pixels_on_page_with(r.pdf, title, [](int red, int g, int b) { return b >= red + 80 && b > g; });
  const std::size_t green = pixels_on_page_with(r.pdf, title, [](int red, int g, int b) { return g >= red + 80 && g > b + 60; });
  const std::size_t red = pixels_on_page_with(r.pdf, title, is_red);
  BOOST_TEST_MESSAGE("robustness figure: " << blue << " blue, " << green << " green and " << red << " red pixels");
  BOOST_TEST(blue > 200u);  // at 100 dpi a 2 pt closed curve over a ≈ 300 px wide polar plot covers ≥ 1000 px
  BOOST_TEST(green > 200u);  // the same, dotted: about half of it inked
  BOOST_TEST(red < 50u);     // anti-aliased edges of other colours at most
  check_html_in_browser(r.html, r.figures.size(), 0);
}
