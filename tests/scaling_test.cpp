// The sparse-solve scaling study (issue 7): its scenarios are thesis.yaml's and valid at every size; a small
// study runs every method, the sparse residuals are at rounding level and all methods agree; the dense limits
// skip with a reason; CSV/JSON have the documented columns; the banded LU and the reusable sparse factorisation
// against dense references; the exponent fit; bad --sequences values are rejected (library and CLI).
#include <sys/wait.h>

#include <boost/test/unit_test.hpp>

#include "walkrun/core/provenance.h"
#include <Eigen/Dense>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "test_support.h"
#include "walkrun/core/planner.h"
#include "walkrun/core/sparse_solve.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/verify/scaling.h"

using namespace walkrun;

namespace {

/// Fast repeat settings: the tests check values, not timings.
ScalingOptions quick(std::vector<int> sequences) {
  ScalingOptions o;
  o.sequences = std::move(sequences);
  o.min_repeats = 1;
  o.max_repeats = 2;
  o.min_seconds = 0.0;
  return o;
}

/// Splits one CSV line (fields may be double-quoted with "" for a quote).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

const MethodResult& result(const ScalingSize& s, ScalingMethod m) {
  for (const MethodResult& r : s.methods)
    if (r.method == m) return r;
  throw std::logic_error("method missing");
}

std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("walkrun-scaling-test-" + name);
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(five_sequences_are_thesis_yaml) {
  const Scenario a = scaling_scenario(5);
  const Scenario b = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  BOOST_TEST_REQUIRE(a.sequences.size() == b.sequences.size());
  for (std::size_t q = 0; q < a.sequences.size(); ++q) {
    BOOST_TEST((a.sequences[q].gait == b.sequences[q].gait));
    BOOST_TEST_REQUIRE(a.sequences[q].footsteps.size() == b.sequences[q].footsteps.size());
    for (std::size_t k = 0; k < a.sequences[q].footsteps.size(); ++k) {
      BOOST_TEST((a.sequences[q].footsteps[k].foot == b.sequences[q].footsteps[k].foot));
      // 1e-12: the YAML decimals against sums of 0.25/0.4 steps, both rounded once or a few times.
      BOOST_TEST((a.sequences[q].footsteps[k].position - b.sequences[q].footsteps[k].position).norm() <= 1e-12);
    }
  }
  BOOST_TEST(a.robot.mass == b.robot.mass);
  BOOST_TEST(a.walking.vrp_height == b.walking.vrp_height);
  BOOST_TEST(a.walking.double_support == b.walking.double_support);
  BOOST_TEST(a.walking.single_support == b.walking.single_support);
  BOOST_TEST(a.walking.transfer == b.walking.transfer);
  BOOST_TEST_REQUIRE(a.running.has_value());
  BOOST_TEST(a.running->stance == b.running->stance);
  BOOST_TEST(a.running->apex_height == b.running->apex_height);
  BOOST_TEST(a.running->touchdown_height == b.running->touchdown_height);
  BOOST_TEST(a.swing.height == b.swing.height);
  BOOST_TEST(plan_stages(a).system.layout.waypoints == 72);  // docs/math.md, "Waypoint counts"
}

BOOST_AUTO_TEST_CASE(scenarios_are_valid_and_plannable_at_every_small_size) {
  for (int s = 1; s <= 12; ++s) {
    BOOST_TEST_CONTEXT(s << " sequences") {
      const Scenario sc = scaling_scenario(s);
      BOOST_TEST(sc.sequences.size() == static_cast<std::size_t>(2 * (s / 2) + 1));
      BOOST_TEST(sc.running.has_value() == (s >= 2));
      const PlanStages st = plan_stages(sc);  // validates
      BOOST_TEST(st.timeline.runs.size() == static_cast<std::size_t>(s / 2));
      // 20 waypoints for the lone walk; each run (14) and following middle-or-last walk (12) adds 26 after
      // the first walk (20) — docs/math.md, "Waypoint counts"; the last walk has 12 as a middle one has.
      BOOST_TEST(st.system.layout.waypoints == (s < 2 ? 20 : 20 + 26 * (s / 2)));
    }
  }
  BOOST_CHECK_THROW((void)scaling_scenario(0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_small_study_runs_every_method_and_they_agree) {
  ScalingOptions o = quick({10, 1, 3});
  o.fit_min_waypoints = 10;
  const ScalingStudy study = run_scaling_study(o);
  BOOST_TEST_REQUIRE(study.sizes.size() == 3u);
  BOOST_TEST(study.sizes[0].sequences == 1);  // ascending
  BOOST_TEST(study.sizes[2].sequences == 10);
  for (const ScalingSize& s : study.sizes) {
    BOOST_TEST_CONTEXT(s.sequences << " sequences") {
      BOOST_TEST(s.unknowns == s.waypoints + 2);
      BOOST_TEST(s.nonzeros > s.unknowns);
      // The natural order is banded: every row is a local equation coupling waypoints ≤ 4 apart (the widest:
      // a run's χ̈_TD,1 row reaches back to x_N of the walk, 4 places; docs/math.md, "walkrun's form").
      BOOST_TEST(s.lower_bandwidth <= 4);
      BOOST_TEST(s.upper_bandwidth <= 4);
      BOOST_TEST(s.assembly_seconds() > 0.0);
      BOOST_TEST_REQUIRE(s.methods.size() == all_scaling_methods().size());
      for (const MethodResult& r : s.methods) {
        BOOST_TEST_CONTEXT(to_string(r.method)) {
          BOOST_TEST_REQUIRE(!r.skipped);
          BOOST_TEST(r.repeats >= 1);
          BOOST_TEST(r.total_seconds > 0.0);
          BOOST_TEST(r.cpu_seconds > 0.0);
          BOOST_TEST(r.factor_nonzeros >= s.unknowns);
          BOOST_TEST(r.fill_in >= 1.0);
          BOOST_TEST(r.memory_bytes > 0.0);
          // Issue 7's bound for every size: backward-stable LUs leave residuals of a few ε (measured ≤ 4e-16);
          // the dense explicit route too at these sizes (its U carries κ(I − G)·ε into the rows, measured 2e-16).
          BOOST_TEST(r.residual <= 1e-12);
          BOOST_TEST(r.bordered_residual <= 1e-12);
          // All agree with KLU: forward errors ≤ κ·ε·(growth) with condest ≲ 1e3 on these plans (measured
          // ≤ 7e-15); 1e-10 as in tests/global_system_test.cpp.
          BOOST_TEST(r.max_difference <= 1e-10);
        }
      }
      BOOST_TEST(result(s, ScalingMethod::klu).max_difference == 0.0);  // the reference
      BOOST_TEST(result(s, ScalingMethod::klu).memory_source == "solver_peak");
      BOOST_TEST(result(s, ScalingMethod::dense_lu).factor_nonzeros == s.unknowns * s.unknowns);
    }
  }
  // Fits over the three sizes (fit_min_waypoints 10 admits all: 20, 46, 150 waypoints).
  bool klu_fit = false;
  for (const ScalingFit& f : study.fits) {
    BOOST_TEST(std::isfinite(f.exponent));
    if (f.quantity != "klu.total_s") continue;
    klu_fit = true;
    BOOST_TEST(f.points == 3);
    BOOST_TEST(f.from_waypoints == 20);
    BOOST_TEST(f.to_waypoints == 150);
  }
  BOOST_TEST(klu_fit);
  BOOST_TEST(study.wall_seconds > 0.0);
  BOOST_TEST(study.peak_rss_bytes > 0u);
}

BOOST_AUTO_TEST_CASE(dense_methods_are_skipped_beyond_their_limits_with_a_reason) {
  ScalingOptions o = quick({1, 10});
  o.methods = {ScalingMethod::dense_lu, ScalingMethod::dense_explicit, ScalingMethod::klu};
  o.dense_memory_limit = 1e5;  // 22² doubles = 3.9 kB fit at 1 sequence; 152² = 185 kB do not at 10
  ScalingStudy study = run_scaling_study(o);
  BOOST_TEST(!result(study.sizes[0], ScalingMethod::dense_lu).skipped);
  for (ScalingMethod m : {ScalingMethod::dense_lu, ScalingMethod::dense_explicit}) {
    const MethodResult& r = result(study.sizes[1], m);
    BOOST_TEST(r.skipped);
    BOOST_TEST(r.skip_reason.find("limit") != std::string::npos);
    BOOST_TEST(r.memory_bytes > 1e5);  // the bytes it would need
  }
  BOOST_TEST(!result(study.sizes[1], ScalingMethod::klu).skipped);

  o.dense_memory_limit = 4e9;
  o.dense_time_limit = 1e-3;  // the 1-sequence run takes ~3 µs; cubic extrapolation to 10 sequences ~1 ms+
  o.sequences = {1, 100};
  study = run_scaling_study(o);
  BOOST_TEST(!result(study.sizes[0], ScalingMethod::dense_lu).skipped);
  const MethodResult& r = result(study.sizes[1], ScalingMethod::dense_lu);
  BOOST_TEST(r.skipped);
  BOOST_TEST(r.skip_reason.find("predicted") != std::string::npos);
  BOOST_TEST(r.skip_reason.find("extrapolation") != std::string::npos);

  // The CSV marks the skipped rows and leaves their measurements empty.
  std::ostringstream csv;
  write_scaling_csv(study, csv);
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);
  int skipped = 0;
  while (std::getline(in, line) && !line.starts_with('#')) {  // '#': the provenance line, last
    const std::vector<std::string> f = csv_fields(line);
    if (f[17] == "skipped") {
      ++skipped;
      BOOST_TEST(f[22].empty());   // total_s
      BOOST_TEST(!f[27].empty());  // memory_bytes: what it would need
      BOOST_TEST(!f[32].empty());  // skip_reason
    }
  }
  BOOST_TEST(skipped >= 1);
}

BOOST_AUTO_TEST_CASE(csv_and_json_have_the_documented_columns) {
  const ScalingStudy study = run_scaling_study(quick({1, 2}));
  BOOST_TEST(std::string(scaling_csv_header()) ==
             "sequences,walks,runs,footsteps,phases,waypoints,targets,unknowns,nonzeros,lower_bandwidth,"
             "upper_bandwidth,timeline_s,vertical_s,flights_s,assembly_s,solve_global_system_s,method,status,repeats,"
             "setup_s,factor_s,solve_s,total_s,cpu_s,us_per_waypoint,factor_nonzeros,fill_in,memory_bytes,memory_source,"
             "residual,bordered_residual,max_difference,skip_reason");
  std::ostringstream csv;
  write_scaling_csv(study, csv);
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);
  BOOST_TEST(line == scaling_csv_header());
  const std::size_t columns = csv_fields(line).size();
  int rows = 0;
  while (std::getline(in, line) && !line.starts_with('#')) {
    const std::vector<std::string> f = csv_fields(line);
    BOOST_TEST(f.size() == columns);
    BOOST_TEST(parse_scaling_method(f[16]).has_value());
    BOOST_TEST(f[17] == "ok");
    BOOST_TEST(std::stod(f[29]) <= 1e-12);  // residual
    ++rows;
  }
  BOOST_TEST(rows == 2 * static_cast<int>(all_scaling_methods().size()));
  // The last line is the provenance: walkrun's version and revision, no one scenario.
  const std::optional<Provenance> p = parse_provenance_comment(line);
  BOOST_REQUIRE(p.has_value());
  BOOST_TEST(p->scenario_hash == 0u);
  BOOST_TEST(p->version == version());

  const nlohmann::json j = scaling_json(study);
  for (const char* key : {"options", "sizes", "fits", "wall_s", "peak_rss_bytes", "machine"})
    BOOST_TEST(j.contains(key), key);
  BOOST_TEST_REQUIRE(j["sizes"].size() == 2u);
  const nlohmann::json& s = j["sizes"][1];
  for (const char* key : {"sequences", "walks", "runs", "footsteps", "phases", "waypoints", "targets", "unknowns",
                          "nonzeros", "lower_bandwidth", "upper_bandwidth", "stages", "methods"})
    BOOST_TEST(s.contains(key), key);
  for (const char* key : {"timeline_s", "vertical_s", "flights_s", "assemble_s", "bordered_s", "assembly_s",
                          "solve_global_system_s", "repeats"})
    BOOST_TEST(s["stages"].contains(key), key);
  BOOST_TEST(s["runs"].get<int>() == 1);
  for (const nlohmann::json& m : s["methods"])
    for (const char* key : {"method", "status", "repeats", "setup_s", "factor_s", "solve_s", "total_s", "cpu_s",
                            "us_per_waypoint", "factor_nonzeros", "fill_in", "memory_bytes", "memory_source",
                            "residual", "bordered_residual", "max_difference"})
      BOOST_TEST(m.contains(key), key);
}

BOOST_AUTO_TEST_CASE(banded_lu_matches_a_dense_lu_with_pivoting) {
  std::mt19937 rng(7007);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int solved = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial * 3;
    const int kl = trial % 5, ku = (trial / 5) % 4;
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i)
      for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j)
        // Zero diagonals every third row (when there are entries on both sides to pivot on; a triangular band
        // would be singular): partial pivoting needed.
        // A triangular band (kl or ku = 0) gets a dominant diagonal: random triangular matrices have condition
        // numbers growing exponentially with n, which would make the bound below vacuous.
        if (!(i == j && i % 3 == 1 && kl > 0 && ku > 0)) {
          const double v = u(rng);
          t.emplace_back(i, j, i == j && (kl == 0 || ku == 0) ? std::copysign(2.0 + std::abs(v), v) : v);
        }
    Eigen::SparseMatrix<double> a(n, n);
    a.setFromTriplets(t.begin(), t.end());
    const Eigen::MatrixXd dense(a);
    const Eigen::FullPivLU<Eigen::MatrixXd> full(dense);
    if (!full.isInvertible() || !(full.rcond() >= 1e-8)) continue;  // a (nearly) singular random draw
    const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 2);
    const Eigen::MatrixXd x = dense.fullPivLu().solve(b);
    BandedLu lu(a, kl, ku);
    lu.factor();
    const Eigen::MatrixXd y = lu.solve(b);
    auto norm1 = [](const Eigen::MatrixXd& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); };
    const double kappa = norm1(dense) * norm1(dense.inverse());
    BOOST_TEST_CONTEXT("n = " << n << ", kl = " << kl << ", ku = " << ku) {
      // Backward stable with partial pivoting: forward error ≤ κ·ε·(growth); 1e3 as in sparse_solve_test.
      BOOST_TEST((y - x).cwiseAbs().maxCoeff() <= 1e3 * 2.2e-16 * kappa * (1.0 + x.cwiseAbs().maxCoeff()));
      BOOST_TEST(lu.stored_entries() == static_cast<Eigen::Index>(n) * (2 * kl + ku + 1));
    }
    ++solved;
  }
  BOOST_TEST_MESSAGE(solved << " of 60 random banded systems solved");
  BOOST_TEST(solved >= 50);  // random draws are regular but for the rare (nearly) singular one
  Eigen::SparseMatrix<double> wide(3, 3);
  wide.insert(2, 0) = 1.0;
  BOOST_CHECK_THROW(BandedLu(wide, 1, 1), std::invalid_argument);  // outside the band
  Eigen::SparseMatrix<double> singular(2, 2);
  singular.insert(0, 1) = 1.0;
  singular.insert(1, 1) = 1.0;
  BandedLu s(singular, 1, 1);
  BOOST_CHECK_THROW(s.factor(), std::runtime_error);
  BandedLu unfactored(singular, 1, 1);
  BOOST_CHECK_THROW((void)unfactored.solve(Eigen::MatrixXd::Ones(2, 1)), std::logic_error);
}

BOOST_AUTO_TEST_CASE(banded_ordering_makes_the_bordered_system_banded) {
  std::mt19937 rng(4242);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanStages st = plan_stages(test::random_walk_run(rng));
    const BorderedSystem k = bordered_system(st.system);
    const BandedOrdering ord = banded_ordering(k.matrix, st.system.layout.waypoints);
    BOOST_TEST_MESSAGE("trial " << trial << ": bandwidths " << ord.lower << ", " << ord.upper);
    BOOST_TEST_CONTEXT("trial " << trial) {
      std::vector<int> sorted = ord.perm;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t i = 0; i < sorted.size(); ++i) BOOST_TEST(sorted[i] == static_cast<int>(i));
      // Local rows couple waypoints ≤ 4 apart (docs/math.md); the rest rows and free targets are placed next
      // to the waypoints they couple to and stay within that, for any walk and run lengths.
      BOOST_TEST(ord.lower <= 4);
      BOOST_TEST(ord.upper <= 4);
      const Eigen::SparseMatrix<double> p = permute_symmetric(k.matrix, ord.perm);
      BandedLu lu(p, ord.lower, ord.upper);  // throws if an entry were outside
      lu.factor();
      Eigen::MatrixXd b(k.rhs.rows(), 2);
      for (Eigen::Index i = 0; i < b.rows(); ++i) b.row(i) = k.rhs.row(ord.perm[static_cast<std::size_t>(i)]);
      const Eigen::MatrixXd y = lu.solve(b);
      Eigen::MatrixXd x(y.rows(), 2);
      for (Eigen::Index i = 0; i < y.rows(); ++i) x.row(ord.perm[static_cast<std::size_t>(i)]) = y.row(i);
      // The planner's (KLU) solution, 1e-10 relative as in tests/global_system_test.cpp.
      Eigen::MatrixXd ref(y.rows(), 2);
      ref << st.solution.waypoints, st.solution.targets.row(st.system.layout.free_targets[0]),
          st.solution.targets.row(st.system.layout.free_targets[1]);
      BOOST_TEST((x - ref).cwiseAbs().maxCoeff() <= 1e-10 * ref.cwiseAbs().maxCoeff());
    }
  }
}

BOOST_AUTO_TEST_CASE(sparse_factorization_steps_equal_solve_sparse) {
  const PlanStages st = plan_stages(scaling_scenario(7));
  const BorderedSystem k = bordered_system(st.system);
  const Eigen::MatrixXd b = k.rhs;
  for (SparseSolver s : {SparseSolver::klu, SparseSolver::umfpack}) {
    BOOST_TEST_CONTEXT(to_string(s)) {
      SparseFactorization f(k.matrix, s);
      BOOST_CHECK_THROW((void)f.solve(b), std::logic_error);
      BOOST_TEST(f.factor_nonzeros() == 0);
      f.analyze();
      f.factor();
      const Eigen::MatrixXd x = f.solve(b);
      const SparseSolution ref = solve_sparse(k.matrix, b, s);
      BOOST_TEST((x - ref.x).cwiseAbs().maxCoeff() == 0.0);  // the same operations in the same order
      BOOST_TEST(f.factor_nonzeros() == ref.factor_nonzeros);
      BOOST_TEST(f.matrix_nonzeros() == k.matrix.nonZeros());
      BOOST_TEST(f.rcond() == ref.rcond);
      BOOST_TEST(f.condest() == ref.condest);
      // The solver-reported peak holds at least the factors' values (8 bytes per L + U entry).
      BOOST_TEST(f.peak_memory_bytes() >= 8u * static_cast<std::size_t>(f.factor_nonzeros()));
      f.factor();  // refactoring the same matrix reuses the analysis
      BOOST_TEST((f.solve(b) - x).cwiseAbs().maxCoeff() == 0.0);
      BOOST_CHECK_THROW((void)f.solve(Eigen::MatrixXd::Ones(3, 1)), std::invalid_argument);
    }
  }
  BOOST_CHECK_THROW(SparseFactorization(Eigen::SparseMatrix<double>(2, 3)), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(fitted_exponent_is_the_log_log_slope) {
  std::vector<double> x, y;
  for (double v : {10.0, 100.0, 1e3, 1e4}) {
    x.push_back(v);
    y.push_back(3.0 * std::pow(v, 1.5));
  }
  BOOST_TEST(*fitted_exponent(x, y) == 1.5, boost::test_tools::tolerance(1e-12));
  x.push_back(1.0);  // below min_x: ignored
  y.push_back(1e9);
  BOOST_TEST(*fitted_exponent(x, y, 10.0) == 1.5, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(!fitted_exponent({100.0}, {1.0}).has_value());
  BOOST_TEST(!fitted_exponent({100.0, 100.0}, {1.0, 2.0}).has_value());
  BOOST_TEST(!fitted_exponent({10.0, 100.0}, {1.0, 0.0}).has_value());  // a zero time is not a point
}

BOOST_AUTO_TEST_CASE(bad_sequence_lists_are_rejected) {
  BOOST_TEST((parse_sequence_list("1,10,100") == std::vector<int>{1, 10, 100}));
  BOOST_TEST((parse_sequence_list("100000") == std::vector<int>{100000}));
  for (const char* bad : {"", "0", "-1", "1,,2", "1,2,", "1,1", "abc", "1.5", " 1", "100001", "1e3", "+5",
                          "99999999999999999999"}) {
    BOOST_TEST_CONTEXT("'" << bad << "'") {
      try {
        (void)parse_sequence_list(bad);
        BOOST_ERROR("accepted");
      } catch (const std::invalid_argument& e) {
        BOOST_TEST(std::string(e.what()).find("(got '" + std::string(bad) + "')") != std::string::npos);
      }
    }
  }
  BOOST_TEST((parse_method_list("klu,banded") == std::vector<ScalingMethod>{ScalingMethod::klu, ScalingMethod::banded}));
  BOOST_CHECK_THROW((void)parse_method_list("klu,lapack"), std::invalid_argument);
  BOOST_CHECK_THROW((void)parse_method_list("klu,klu"), std::invalid_argument);
  ScalingOptions o = quick({0});
  BOOST_CHECK_THROW((void)run_scaling_study(o), std::invalid_argument);
  o.sequences = {};
  BOOST_CHECK_THROW((void)run_scaling_study(o), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(cli_writes_both_files_and_rejects_bad_sizes_writing_nothing) {
  const std::string cli = WALKRUN_CLI;
  BOOST_TEST_REQUIRE(std::filesystem::exists(cli), "build the walkrun target first: " << cli);
  const std::filesystem::path bad = fresh_dir("bad");
  for (const char* arg : {"0,10", "1,x", "10,10"}) {
    const std::string cmd = cli + " scale --sequences '" + arg + "' --out " + bad.string() + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    BOOST_TEST(WIFEXITED(status));
    BOOST_TEST(WEXITSTATUS(status) == 2, arg);
    BOOST_TEST(!std::filesystem::exists(bad), arg);
  }
  const std::filesystem::path good = fresh_dir("good");
  const std::string cmd = cli + " scale --sequences 1,2 --max-repeats 3 --out " + good.string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  BOOST_TEST(WIFEXITED(status));
  BOOST_TEST(WEXITSTATUS(status) == 0);
  std::ifstream csv(good / "scaling.csv");
  std::string header;
  std::getline(csv, header);
  BOOST_TEST(header == scaling_csv_header());
  std::ifstream json_file(good / "scaling.json");
  const nlohmann::json j = nlohmann::json::parse(json_file);
  BOOST_TEST(j["sizes"].size() == 2u);
  BOOST_TEST(j.contains("walkrun"));
  std::filesystem::remove_all(good);
}
