// Provenance (walkrun/core/provenance.h): the scenario content hash sees every value and nothing else; the CSV and
// JSON forms read back what was written.
#include <boost/test/unit_test.hpp>
#include <filesystem>
#include <functional>
#include <set>
#include <string>

#include "walkrun/core/provenance.h"
#include "walkrun/io/provenance_json.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

namespace {
Scenario thesis() { return load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml"); }
}  // namespace

BOOST_AUTO_TEST_CASE(the_hash_changes_with_every_value) {
  const Scenario base = thesis();
  const std::uint64_t h = scenario_content_hash(base);
  // One change per field group; each must give a new hash, all different from each other.
  const std::vector<std::function<void(Scenario&)>> changes = {
      [](Scenario& s) { s.robot.mass += 1e-9; },
      [](Scenario& s) { s.robot.foot_width = 0.11; },
      [](Scenario& s) { s.walking.vrp_height = 0.86; },
      [](Scenario& s) { s.walking.ecmp = EcmpPlacement::heel_to_toe; },
      [](Scenario& s) { s.walking.transfer = 0.5; },
      [](Scenario& s) { s.running->stance = 0.13; },
      [](Scenario& s) { s.running->focus_depth = 0.3; },
      [](Scenario& s) { s.swing.height = 0.09; },
      [](Scenario& s) { s.start_left.x() = 0.01; },
      [](Scenario& s) { s.sequences[1].footsteps[2].position.z() = 0.001; },
      [](Scenario& s) { s.sequences[4].footsteps.pop_back(); },
      [](Scenario& s) { std::swap(s.start_left, s.start_right); },
  };
  std::set<std::uint64_t> seen{h};
  for (std::size_t i = 0; i < changes.size(); ++i) {
    Scenario s = base;
    changes[i](s);
    BOOST_TEST_CONTEXT("change " << i) { BOOST_TEST(seen.insert(scenario_content_hash(s)).second); }
  }
  // The same values in another layout (the canonical YAML of the scenario, without the file's comments) hash alike.
  BOOST_TEST(scenario_content_hash(parse_scenario(scenario_yaml(base))) == h);
  BOOST_TEST(h != 0u);
}

BOOST_AUTO_TEST_CASE(csv_and_json_forms_read_back) {
  const Provenance p = current_provenance(scenario_content_hash(thesis()));
  BOOST_TEST(p.version == version());
  BOOST_TEST(p.revision == git_revision());
  const std::string line = provenance_comment(p);
  BOOST_TEST(line.starts_with("# walkrun provenance: scenario fnv1a64:"), line);
  BOOST_TEST((parse_provenance_comment(line).value() == p));
  BOOST_TEST((parse_provenance_comment(line + "\r").value() == p));  // a CSV with CRLF line ends
  BOOST_TEST(!parse_provenance_comment("t,gait,phase").has_value());
  BOOST_TEST(!parse_provenance_comment("# walkrun provenance: scenario fnv1a64:12, walkrun 1, revision x").has_value());
  nlohmann::json file;
  file["provenance"] = provenance_json(p);
  BOOST_TEST((provenance_from_json(file).value() == p));
  BOOST_TEST(!provenance_from_json(nlohmann::json{{"b", 0.29}}).has_value());
  file["provenance"]["scenario"] = "sha1:abc";
  BOOST_TEST(!provenance_from_json(file).has_value());
  BOOST_TEST(format_scenario_hash(0) == "none");
  BOOST_TEST(parse_scenario_hash("none").value() == 0u);
  BOOST_TEST(parse_scenario_hash(format_scenario_hash(0x0123456789abcdefull)).value() == 0x0123456789abcdefull);
}
