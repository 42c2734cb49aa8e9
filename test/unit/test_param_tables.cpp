// The parameter tables (pole_quad/params/param_table.h) are the one declaration of every
// parameter a node reads: this test fails when cfg/*.cfg (name, type, default, min, max) or
// config/*.yaml (every key and value) disagrees with them, when a table default lies outside its
// range, or when docs/parameters.md is not what the tables generate
// (POLE_QUAD_WRITE_PARAMETERS_MD=1 rewrites it).
//
// The .cfg files are read as text, not run: running them needs dynamic_reconfigure's Python
// generator and writes generated files, while their gen.add(...) calls are one fixed
// declarative shape that a small parser reads exactly; any gen.add it cannot parse fails.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pole_quad/control/control_param_table.h"
#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/params/node_params.h"
#include "pole_quad/params/param_yaml.h"
#include "pole_quad/vision/vision_param_table.h"

namespace pq = pole_quad::params;

namespace {

std::string source(const std::string& rel) { return std::string(POLE_QUAD_SOURCE_DIR) + "/" + rel; }

std::string readFile(const std::string& path) {
  std::string text, error;
  EXPECT_TRUE(pq::readTextFile(path, &text, &error)) << error;
  return text;
}

bool sameNumber(double a, double b) {
  // config/mikrokopter.yaml writes 0.1 deg in rad with 11 digits: a relative 1e-8.
  return a == b || std::fabs(a - b) <= 1e-8 * std::max(std::fabs(a), std::fabs(b));
}

// One gen.add(name, type, level, description, default[, min, max][, edit_method=...]).
struct CfgEntry {
  std::string name, type, def, min, max;
};

// Splits the arguments of a call at top-level commas (outside quotes and brackets).
std::vector<std::string> splitArgs(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : s) {
    if (quote) {
      cur += c;
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') quote = c;
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  for (std::string& a : out) {
    const std::size_t b = a.find_first_not_of(" \t\n");
    const std::size_t e = a.find_last_not_of(" \t\n");
    a = b == std::string::npos ? "" : a.substr(b, e - b + 1);
  }
  return out;
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

std::vector<CfgEntry> parseCfg(const std::string& text) {
  // Comments out first (no '#' inside the files' strings is at a comment position).
  std::string code;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    bool in_string = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '"') in_string = !in_string;
      if (line[i] == '#' && !in_string) {
        line.resize(i);
        break;
      }
    }
    code += line + "\n";
  }
  std::vector<CfgEntry> out;
  std::size_t pos = 0;
  while ((pos = code.find("gen.add(", pos)) != std::string::npos) {
    std::size_t i = pos + 8;
    int depth = 1;
    char quote = 0;
    for (; i < code.size() && depth > 0; ++i) {
      const char c = code[i];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '(') {
        ++depth;
      } else if (c == ')') {
        --depth;
      }
    }
    std::vector<std::string> args = splitArgs(code.substr(pos + 8, i - 1 - (pos + 8)));
    std::vector<std::string> positional;
    for (const std::string& a : args)
      if (a.find('=') == std::string::npos || a.front() == '"') positional.push_back(a);
    EXPECT_GE(positional.size(), 5u) << "unparsed gen.add: " << code.substr(pos, i - pos);
    if (positional.size() >= 5) {
      CfgEntry e;
      e.name = unquote(positional[0]);
      e.type = positional[1];
      e.def = unquote(positional[4]);
      if (positional.size() >= 7) {
        e.min = positional[5];
        e.max = positional[6];
      }
      out.push_back(e);
    }
    pos = i;
  }
  return out;
}

double number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_TRUE(end != s.c_str() && *end == '\0') << "not a number: " << s;
  return v;
}

}  // namespace

TEST(ParamTables, EveryDefaultLiesInsideItsRangeAndNamesAreUnique) {
  std::size_t count = 0;
  for (const pq::NodeParams& n : pq::nodeParams()) {
    std::set<std::string> names;
    for (const pq::Entry* e : n.entries()) {
      ++count;
      EXPECT_TRUE(names.insert(e->name).second) << n.node << ": " << e->name << " twice";
      EXPECT_FALSE(e->description.empty()) << n.node << ": " << e->name;
      if (e->isNumber()) {
        EXPECT_TRUE(pq::inRange(*e, e->default_value.number))
            << n.node << ": " << e->name << " = " << e->default_value.number << " outside "
            << pq::formatRange(*e);
        EXPECT_TRUE(std::isfinite(e->range.min) && std::isfinite(e->range.max))
            << n.node << ": " << e->name << " has no range";
      }
      if (e->type == pq::Type::kEnum) {
        EXPECT_FALSE(e->default_value.text.empty()) << n.node << ": " << e->name;
      }
      if (e->type == pq::Type::kString && !e->choices.empty()) {
        bool known = false;
        for (const std::string& c : e->choices) known = known || c == e->default_value.text;
        EXPECT_TRUE(known) << n.node << ": " << e->name << " = " << e->default_value.text;
      }
    }
  }
  EXPECT_GE(count, 200u);
}

TEST(ParamTables, TheValidatorRefusesEachRangeEnd) {
  // A table's own check: just outside each end is named, the ends themselves pass.
  for (const pq::NodeParams& n : pq::nodeParams()) {
    for (const pq::Entry* e : n.entries()) {
      if (!e->isNumber()) continue;
      EXPECT_TRUE(pq::inRange(*e, e->range.max)) << e->name;
      EXPECT_FALSE(pq::inRange(*e, std::nextafter(e->range.max, 1e300))) << e->name;
      EXPECT_EQ(pq::inRange(*e, e->range.min), !e->range.min_open) << e->name;
      EXPECT_FALSE(pq::inRange(*e, std::nan(""))) << e->name;
    }
  }
}

TEST(ParamTables, CfgFilesAgreeWithTheTables) {
  for (const pq::NodeParams& n : pq::nodeParams()) {
    const std::vector<CfgEntry> cfg = parseCfg(readFile(source(n.cfg)));
    EXPECT_FALSE(cfg.empty()) << n.cfg;
    std::set<std::string> in_cfg;
    for (const CfgEntry& c : cfg) {
      in_cfg.insert(c.name);
      const pq::Entry* e = n.find(c.name);
      ASSERT_NE(e, nullptr) << n.cfg << ": " << c.name << " is in no table of " << n.node;
      EXPECT_EQ(e->change, pq::Change::kReconfigurable)
          << n.cfg << ": " << c.name << " is start-up only in the table";
      const std::string where = n.cfg + ": " + c.name;
      switch (e->type) {
        case pq::Type::kBool:
          EXPECT_EQ(c.type, "bool_t") << where;
          EXPECT_EQ(c.def, e->default_value.number != 0.0 ? "True" : "False") << where;
          break;
        case pq::Type::kString:
        case pq::Type::kEnum:
          EXPECT_EQ(c.type, "str_t") << where;
          EXPECT_EQ(c.def, e->default_value.text) << where;
          break;
        default:
          EXPECT_EQ(c.type, e->type == pq::Type::kInt ? "int_t" : "double_t") << where;
          EXPECT_TRUE(sameNumber(number(c.def), e->default_value.number))
              << where << ": default " << c.def << ", table " << e->default_value.number;
          ASSERT_FALSE(c.min.empty()) << where << " has no range";
          EXPECT_EQ(number(c.min), e->range.min) << where << ": min";
          EXPECT_EQ(number(c.max), e->range.max) << where << ": max";
      }
    }
    for (const pq::Entry* e : n.entries()) {
      if (e->change == pq::Change::kReconfigurable) {
        EXPECT_EQ(in_cfg.count(e->name), 1u)
            << e->name << " is reconfigurable but not in " << n.cfg;
      }
    }
  }
}

TEST(ParamTables, ConfigFilesHoldTheTableDefaultsAndNoUnknownKey) {
  for (const pq::NodeParams& n : pq::nodeParams()) {
    std::vector<std::pair<std::string, std::string>> scalars;
    std::string error;
    ASSERT_TRUE(pq::flattenYaml(readFile(source(n.config)), n.config, &scalars, &error)) << error;
    EXPECT_GE(scalars.size(), 4u) << n.config;
    for (const auto& kv : scalars) {
      const pq::Entry* e = n.find(kv.first);
      EXPECT_NE(e, nullptr) << n.config << ": " << kv.first << " is read by no table of " << n.node;
      if (e == nullptr) continue;
      pq::Value v;
      ASSERT_TRUE(pq::parseText(*e, kv.second, &v, &error)) << n.config << ": " << error;
      const std::string where = n.config + ": " + kv.first + " = " + kv.second;
      if (e->type == pq::Type::kString || e->type == pq::Type::kEnum) {
        EXPECT_EQ(v.text, e->default_value.text) << where;
      } else {
        EXPECT_TRUE(sameNumber(v.number, e->default_value.number))
            << where << ", table default " << pq::formatValue(*e, e->default_value);
      }
    }
  }
}

TEST(ParamTables, TheYamlLoaderReadsTypesAndRefusesMistypedValues) {
  const pq::NodeParams* tracker = nullptr;
  for (const pq::NodeParams& n : pq::nodeParams())
    if (n.node == "pole_tracker") tracker = &n;
  ASSERT_NE(tracker, nullptr);
  // The calibration is camera/camera_info's, not a parameter of the tracker.
  EXPECT_EQ(tracker->find("camera/fx"), nullptr);
  EXPECT_NE(tracker->find("backend"), nullptr);
  pq::Value v;
  std::string error;
  const pq::Entry& inliers = *tracker->find("min_inliers");
  EXPECT_EQ(pq::formatRange(inliers), "[2, 240]");
  pole_quad::vision::VisionParams vp;
  ASSERT_TRUE(pq::parseText(inliers, "15.5", &v, &error));
  EXPECT_FALSE(pq::assign(inliers, &vp, v, &error));  // a fraction for an int
  EXPECT_EQ(vp.tracker.min_inliers, 15);
  ASSERT_TRUE(pq::parseText(inliers, "20", &v, &error));
  EXPECT_TRUE(pq::assign(inliers, &vp, v, &error)) << error;
  EXPECT_EQ(vp.tracker.min_inliers, 20);
  // The YAML loader over the same table: a value of the wrong type is named, not ignored.
  EXPECT_FALSE(pq::loadYaml("min_inliers: many\n", "t.yaml", pole_quad::vision::visionParamTable(),
                            &vp, &error));
  EXPECT_EQ(error, "min_inliers = 'many' (must be a number)");
  EXPECT_TRUE(pq::loadYaml("min_inliers: 30\ncamera: {fx: 1}\n", "t.yaml",
                           pole_quad::vision::visionParamTable(), &vp, &error))
      << error;
  EXPECT_EQ(vp.tracker.min_inliers, 30);
  EXPECT_FALSE(pq::parseText(inliers, "abc", &v, &error));
  EXPECT_EQ(error, "min_inliers = 'abc' (must be a number)");
  EXPECT_FALSE(pq::parseText(*tracker->find("backend"), "hough", &v, &error));
  EXPECT_EQ(error, "backend = 'hough' (must be ransac or visp)");
}

TEST(ParamTables, DocsParametersMdIsGeneratedFromTheTables) {
  const std::string path = source("docs/parameters.md");
  const std::string md = pq::parametersMarkdown();
  if (const char* w = std::getenv("POLE_QUAD_WRITE_PARAMETERS_MD"); w && std::string(w) == "1") {
    std::ofstream(path) << md;
  }
  std::string text, error;
  ASSERT_TRUE(pq::readTextFile(path, &text, &error))
      << error << " (POLE_QUAD_WRITE_PARAMETERS_MD=1 test_param_tables writes it)";
  EXPECT_TRUE(text == md) << "docs/parameters.md is out of date with the parameter tables: run "
                             "POLE_QUAD_WRITE_PARAMETERS_MD=1 test_param_tables";
  for (const pq::NodeParams& n : pq::nodeParams()) {
    EXPECT_NE(text.find("\n## " + n.node + "\n"), std::string::npos) << n.node;
    for (const pq::Entry* e : n.entries())
      EXPECT_NE(text.find("| `" + e->name + "` |"), std::string::npos) << e->name;
  }
}

TEST(ParamTables, ValidateNamesEachValueOutsideItsRangeAsTheStartUpChecksDo) {
  pole_quad::control::ServoCycleParams c;
  c.watchdog_period_s = 0.0;  // an open lower end: 0 is refused
  std::vector<std::string> e = pole_quad::control::validate(c);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "watchdog_period_s = 0 (must be in (0, 0.1])");
  c = pole_quad::control::ServoCycleParams();
  c.altitude_timeout_s = 5.0;  // the closed upper end passes
  EXPECT_TRUE(pole_quad::control::validate(c).empty());
  pole_quad::estimation::HorizontalEkfParams h;
  h.imu_gate.max_anchor_age_s = std::nan("");
  e = pole_quad::estimation::validate(h);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "imu_gate/max_anchor_age_s = nan (must be in (0, 60])");
}

TEST(ParamTables, TheYamlLoaderKeepsDefaultsForAbsentNullOrMisshapenKeys) {
  using pole_quad::estimation::AltitudeKfParams;
  const auto& table = pole_quad::estimation::altitudeKfParamTable();
  AltitudeKfParams a;
  std::string error;
  ASSERT_TRUE(pq::loadYaml("", "empty.yaml", table, &a, &error)) << error;
  ASSERT_TRUE(
      pq::loadYaml("sonar_sigma_m: ~\nsonar_scale: [1, 2]\nimu_gate: {enabled: false}\n"
                   "gate_probability: 0.99  # a comment\n",
                   "a.yaml", table, &a, &error))
      << error;
  EXPECT_DOUBLE_EQ(a.sonar_sigma_m, AltitudeKfParams().sonar_sigma_m);
  EXPECT_DOUBLE_EQ(a.sonar_scale, 1.0);
  EXPECT_FALSE(a.imu_gate.enabled);
  EXPECT_DOUBLE_EQ(a.gate_probability, 0.99);
  EXPECT_FALSE(pq::loadYaml("- 1\n", "list.yaml", table, &a, &error));
  EXPECT_EQ(error, "list.yaml is not a map of names to values");
  EXPECT_FALSE(pq::loadYaml("a: [\n", "bad.yaml", table, &a, &error));
  EXPECT_EQ(error.rfind("cannot parse bad.yaml: ", 0), 0u) << error;
  EXPECT_FALSE(pq::loadYaml("imu_gate: {enabled: 2}\n", "b.yaml", table, &a, &error));
  EXPECT_EQ(error, "imu_gate/enabled = '2' (must be true or false)");
}
