// Every parameter reaches every front end from its one field list
// (core/fields.hpp): scenario YAML, --set (apply_override), the ROS parameter
// names, docs/scenario.md; python/tests checks the Python attributes.
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>

#include <clfnav/scenario/scenario.hpp>

namespace clfnav::scenario {
namespace {

using io::FormatError;

const std::string kSource = CLFNAV_SOURCE_DIR;

std::string docs_text() {
  std::ifstream file(kSource + "/docs/scenario.md");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// One field of every params struct, a value that is not its default, and
/// the member it must reach.
struct Probe {
  std::string section, key, value;
  std::function<double(const Scenario&)> member;
};

std::vector<Probe> probes() {
  return {
      {"clf", "alpha", "3",
       [](const Scenario& s) {
         return s.clf.alpha;
       }},
      {"robot", "max_yaw_rate", "0.6",
       [](const Scenario& s) {
         return s.robot.max_yaw_rate;
       }},
      {"robot", "com_height", "0.9",
       [](const Scenario& s) {
         return s.alip.com_height;
       }},
      {"map", "side", "6",
       [](const Scenario& s) {
         return s.map.side;
       }},
      {"map", "max_slope", "0.5",
       [](const Scenario& s) {
         return s.map.terrain.max_slope;
       }},
      {"planner", "kappa", "1",
       [](const Scenario& s) {
         return s.planner.kappa;
       }},
      {"system", "resume_angle", "0.2",
       [](const Scenario& s) {
         return s.system.resume_angle;
       }},
      {"reactive", "rate", "200",
       [](const Scenario& s) {
         return s.reactive.rate;
       }},
      {"reactive", "barrier_rate", "3",
       [](const Scenario& s) {
         return s.reactive.safety.barrier_rate;
       }},
      {"global", "mark_radius", "0.5",
       [](const Scenario& s) {
         return s.global.mark_radius;
       }},
      {"subgoal", "radius", "2",
       [](const Scenario& s) {
         return s.subgoal.radius;
       }},
      {"branches", "decision_spacing", "3",
       [](const Scenario& s) {
         return s.branches.decision_spacing;
       }},
      {"tracking", "range", "4",
       [](const Scenario& s) {
         return s.tracking.range;
       }},
      {"track_filter", "gate", "0.5",
       [](const Scenario& s) {
         return s.track_filter.gate;
       }},
  };
}

TEST(Parameters, OneFieldOfEveryStructReachesYamlSetRosAndDocs) {
  const std::vector<std::string> ros = parameter_names('/');
  const std::string docs = docs_text();
  for (const Probe& p : probes()) {
    SCOPED_TRACE(p.section + "." + p.key);
    const double want = std::stod(p.value);
    const Scenario yaml = parse_scenario(
        "world: {generator: wave_field}\n" + p.section + ":\n  " + p.key + ": " + p.value + "\n",
        "s.yaml", "");
    EXPECT_EQ(p.member(yaml), want) << "YAML";
    Scenario set;
    apply_override(set, p.section + "." + p.key, p.value);
    EXPECT_EQ(p.member(set), want) << "--set";
    EXPECT_NE(p.member(Scenario{}), want) << "the probe's value must not be the default";
    EXPECT_NE(std::find(ros.begin(), ros.end(), p.section + "/" + p.key), ros.end()) << "ROS";
    // The row sits in its section's table of the docs.
    const std::size_t table = docs.find("### `" + p.section + "`");
    ASSERT_NE(table, std::string::npos) << "docs";
    const std::size_t next = docs.find("\n### ", table + 1);
    const std::size_t row = docs.find("| `" + p.key + "` |", table);
    EXPECT_TRUE(row != std::string::npos && row < next) << "docs";
  }
  // A generator's field (the registry's alternatives) reaches world.params.
  const Scenario w =
      parse_scenario("world:\n  generator: spiral_maze\n  params: {corridor: 1.5}\n", "s.yaml", "");
  EXPECT_EQ(std::get<worlds::SpiralParams>(w.world.generator_params).corridor, 1.5);
  // ... and --set world.params.KEY; a world without a generator has none.
  Scenario set = parse_scenario("world: {generator: spiral_maze}\n", "s.yaml", "");
  apply_override(set, "world.params.corridor", "1.5");
  EXPECT_EQ(std::get<worlds::SpiralParams>(set.world.generator_params).corridor, 1.5);
  EXPECT_THROW(apply_override(set, "world.params.no_such_key", "1"), FormatError);
  EXPECT_THROW(apply_override(set, "world.params.corridor", "-1"), FormatError);
  Scenario file;
  file.world.file = "map.pgm";
  EXPECT_THROW(apply_override(file, "world.params.corridor", "1.5"), FormatError);
}

TEST(Parameters, EveryFieldIsInTheDocsAndTheRosTableOnce) {
  const std::vector<std::string> ros = parameter_names('/');
  const std::string docs = docs_text();
  Scenario s;
  const auto fields = parameter_fields(s);
  ASSERT_EQ(fields.size(), ros.size());
  ASSERT_GT(fields.size(), 120u);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto& [section, e] = fields[i];
    EXPECT_EQ(ros[i], section + "/" + e.key);
    EXPECT_EQ(std::count(ros.begin(), ros.end(), ros[i]), 1) << ros[i] << " twice";
    EXPECT_NE(docs.find("| `" + e.key + "` | " + e.unit + " | " + e.default_text + " | "),
              std::string::npos)
        << ros[i];
  }
}

/// A text just outside a field's range, or empty when the range is every
/// finite number.
std::string outside(const Range& r) {
  if (std::isfinite(r.lo)) return field_value_text(r.lo_open ? r.lo : r.lo - 1.0);
  if (std::isfinite(r.hi)) return field_value_text(r.hi_open ? r.hi : r.hi + 1.0);
  return r.contains(kInfinity) ? "" : "inf";
}

TEST(Parameters, EveryNumberOutsideItsRangeIsRejectedNamingIt) {
  Scenario reference;
  for (const auto& [section, e] : parameter_fields(reference)) {
    const std::string name = section + "." + e.key;
    if (!e.bounds) continue;
    const std::string bad = outside(*e.bounds);
    if (bad.empty()) continue;
    Scenario s;
    try {
      apply_override(s, name, bad);
      ADD_FAILURE() << name << " = " << bad << " was taken (range " << e.range << ")";
    } catch (const FormatError& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  }
}

TEST(Parameters, EveryDefaultIsInItsRangeAndReadsBackAsItsText) {
  Scenario s;
  for (auto& [section, e] : parameter_fields(s)) {
    const std::string name = section + "." + e.key;
    EXPECT_EQ(e.get(), e.default_text) << name;
    if (e.bounds) {
      EXPECT_TRUE(e.bounds->contains(parse_field_value<double>(e.default_text))) << name;
    }
    e.set(e.get());
    EXPECT_EQ(e.get(), e.default_text) << name;
  }
}

}  // namespace
}  // namespace clfnav::scenario
