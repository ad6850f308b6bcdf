// The core's parameter table (domus/params.hpp): it covers every field of ExtractionParams
// and LevellingParams (read from the headers), gives each the kind of its declared type and
// the option name without the unit suffix, reaches the right field, and rejects unknown names
// and bad values with domus::Error(domain) naming the parameter.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "domus/error.hpp"
#include "domus/params.hpp"

namespace {

struct HeaderField {
  std::string type, name, value;
};

// The fields of `struct Name {` in a public header, in declaration order.
std::vector<HeaderField> header_fields(const std::string& header, const std::string& name) {
  std::ifstream f(std::string(DOMUS_SOURCE_DIR) + "/foreign/include/domus/" + header);
  EXPECT_TRUE(f) << header << " not found";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const auto begin = text.find("struct " + name + " {");
  EXPECT_NE(begin, std::string::npos) << name;
  if (begin == std::string::npos) return {};
  const auto end = text.find("\n};", begin);
  const std::string body = text.substr(begin, end - begin);
  const std::regex field(R"(\n\s*([\w:]+)\s+(\w+)\s*=\s*([^;]+);)");
  std::vector<HeaderField> out;
  for (std::sregex_iterator it(body.begin(), body.end(), field), stop; it != stop; ++it)
    out.push_back({(*it)[1], (*it)[2], (*it)[3]});
  return out;
}

domus::ParamKind kind_of_type(const std::string& type) {
  if (type == "double") return domus::ParamKind::real;
  if (type == "int") return domus::ParamKind::integer;
  if (type == "std::size_t") return domus::ParamKind::size;
  EXPECT_EQ(type, "bool");
  return domus::ParamKind::boolean;
}

template <class F>
domus::Error error_of(F&& f) {
  try {
    f();
  } catch (const domus::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no domus::Error";
  return domus::Error(domus::ErrorKind::internal, "none");
}

}  // namespace

TEST(Params, TableListsEveryHeaderFieldInOrder) {
  std::vector<HeaderField> fields = header_fields("extraction.hpp", "ExtractionParams");
  ASSERT_GE(fields.size(), 30u) << "parsed too few fields of ExtractionParams";
  const std::size_t n_extraction = fields.size();
  for (const auto& f : header_fields("levelling.hpp", "LevellingParams"))
    if (f.type != "InputFrame") fields.push_back(f);
  ASSERT_EQ(fields.size(), n_extraction + 7) << "LevellingParams has 7 numeric fields";

  const auto& table = domus::param_table();
  ASSERT_EQ(table.size(), fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    EXPECT_EQ(table[i].name, fields[i].name) << i;
    EXPECT_EQ(table[i].kind, kind_of_type(fields[i].type)) << fields[i].name;
    EXPECT_EQ(table[i].levelling(), i >= n_extraction) << fields[i].name;
    EXPECT_FALSE(table[i].doc.empty()) << fields[i].name;
    EXPECT_EQ(table[i].doc.find('\n'), std::string::npos) << fields[i].name;
  }
}

TEST(Params, DefaultsAreTheHeaderDefaults) {
  const domus::ExtractionParams ex;
  const domus::LevellingParams lv;
  std::vector<HeaderField> fields = header_fields("extraction.hpp", "ExtractionParams");
  for (const auto& f : header_fields("levelling.hpp", "LevellingParams"))
    if (f.type != "InputFrame") fields.push_back(f);
  for (const auto& f : fields) {
    const domus::ParamInfo* p = domus::find_param(f.name);
    ASSERT_NE(p, nullptr) << f.name;
    const domus::ParamValue v = domus::get_param(*p, ex, lv);
    if (f.type == "bool") {
      EXPECT_EQ(std::get<bool>(v), f.value == "true") << f.name;
    } else if (f.type == "double") {
      EXPECT_DOUBLE_EQ(std::get<double>(v), std::stod(f.value)) << f.name;
    } else {
      EXPECT_EQ(std::get<long long>(v), std::stoll(f.value)) << f.name;
    }
  }
  EXPECT_DOUBLE_EQ(std::get<double>(domus::get_param(*domus::find_param("floor_cut_m"), ex, lv)), 0.10);
  EXPECT_EQ(std::get<long long>(domus::get_param(*domus::find_param("max_samples"), ex, lv)), 20000);
}

TEST(Params, OptionNamesDropTheUnitSuffix) {
  EXPECT_EQ(domus::param_option_name("floor_cut_m"), "floor_cut");
  EXPECT_EQ(domus::param_option_name("min_horizontal_area_m2"), "min_horizontal_area");
  EXPECT_EQ(domus::param_option_name("prior_cone_deg"), "prior_cone");
  EXPECT_EQ(domus::param_option_name("dp_epsilon_frac"), "dp_epsilon_frac");
  EXPECT_EQ(domus::param_option_name("cluster_gap_cells"), "cluster_gap_cells");
  EXPECT_EQ(domus::param_option_name("_m"), "_m");  // nothing would be left
  std::set<std::string> options, names;
  for (const auto& p : domus::param_table()) {
    EXPECT_EQ(p.option, domus::param_option_name(p.name));
    EXPECT_TRUE(options.insert(p.option).second) << "duplicate option " << p.option;
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate name " << p.name;
    EXPECT_EQ(domus::find_param_option(p.option), &p);
    EXPECT_EQ(domus::find_param(p.name), &p);
  }
  EXPECT_EQ(domus::find_param("floor_cut"), nullptr);
  EXPECT_EQ(domus::find_param_option("floor_cut_m"), nullptr);
}

TEST(Params, UnitsFollowTheSuffix) {
  for (const auto& p : domus::param_table()) {
    const std::string& n = p.name;
    auto ends = [&](const std::string& s) { return n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0; };
    std::string expected = p.unit;  // no rule: anything
    if (ends("_m2")) expected = "m^2";
    else if (ends("_m")) expected = "m";
    else if (ends("_deg")) expected = "deg";
    else if (ends("_cells")) expected = "cells";
    else if (ends("_frac") || p.kind == domus::ParamKind::boolean) expected = "";
    EXPECT_EQ(p.unit, expected) << n;
  }
  EXPECT_EQ(domus::find_param("max_samples")->unit, "points");
  EXPECT_STREQ(domus::to_string(domus::ParamKind::real), "real");
  EXPECT_STREQ(domus::to_string(domus::ParamKind::integer), "int");
  EXPECT_STREQ(domus::to_string(domus::ParamKind::size), "size");
  EXPECT_STREQ(domus::to_string(domus::ParamKind::boolean), "bool");
}

// Setting each parameter to a distinct value through the table changes that field only.
TEST(Params, EveryEntryReachesItsOwnField) {
  const auto& table = domus::param_table();
  domus::ExtractionParams ex;
  domus::LevellingParams lv;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& p = table[i];
    switch (p.kind) {
      case domus::ParamKind::real: domus::set_param_value(p, ex, lv, 1000.0 + double(i)); break;
      case domus::ParamKind::integer:
      case domus::ParamKind::size: domus::set_param_value(p, ex, lv, 1000LL + static_cast<long long>(i)); break;
      case domus::ParamKind::boolean: domus::set_param_value(p, ex, lv, i % 2 == 0); break;
    }
  }
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& p = table[i];
    const domus::ParamValue v = domus::get_param(p, ex, lv);
    switch (p.kind) {
      case domus::ParamKind::real: EXPECT_EQ(std::get<double>(v), 1000.0 + double(i)) << p.name; break;
      case domus::ParamKind::integer:
      case domus::ParamKind::size: EXPECT_EQ(std::get<long long>(v), 1000LL + static_cast<long long>(i)) << p.name; break;
      case domus::ParamKind::boolean: EXPECT_EQ(std::get<bool>(v), i % 2 == 0) << p.name; break;
    }
  }
  EXPECT_EQ(ex.floor_cut_m, 1000.0);  // the first entry
  EXPECT_EQ(lv.max_camera_height_m, 1000.0 + double(table.size() - 1));  // the last one
  EXPECT_EQ(lv.frame, domus::InputFrame::automatic);
}

TEST(Params, SetFromText) {
  domus::ExtractionParams ex;
  domus::LevellingParams lv;
  domus::set_param(ex, lv, "floor_cut_m", "0.25");
  domus::set_param(ex, lv, "cluster_gap_cells", "-4");  // a range error is validate()'s
  domus::set_param(ex, lv, "min_leg_points", "12");
  domus::set_param(ex, lv, "keep_indices", "off");
  domus::set_param(ex, lv, "adapt_density", "yes");
  domus::set_param(ex, lv, "max_samples", "500");
  domus::set_param(ex, lv, "prior_cone_deg", "1e1");
  EXPECT_EQ(ex.floor_cut_m, 0.25);
  EXPECT_EQ(ex.cluster_gap_cells, -4);
  EXPECT_EQ(ex.min_leg_points, 12u);
  EXPECT_FALSE(ex.keep_indices);
  EXPECT_TRUE(ex.adapt_density);
  EXPECT_EQ(lv.max_samples, 500u);
  EXPECT_EQ(lv.prior_cone_deg, 10.0);
  EXPECT_THROW(domus::validate(ex), domus::Error);
}

TEST(Params, BadNamesAndValuesAreDomainErrors) {
  struct Case {
    std::string name, text, mention;
  };
  const std::vector<Case> cases = {
      {"nosuch", "1", "unknown parameter 'nosuch'"},
      {"floor_cut", "0.1", "unknown parameter 'floor_cut'"},  // the option name is not a C++ name
      {"cell_m", "abc", "needs a finite number [m]"},
      {"cell_m", "", "needs a finite number"},
      {"cell_m", "inf", "finite"},
      {"cell_m", "nan", "finite"},
      {"cell_m", "1e999", "finite"},
      {"cell_m", "0.1x", "0.1x"},
      {"cell_m", "0x10", "needs a finite number"},  // hexadecimal (strtod read 16)
      {"cluster_gap_cells", "1.5", "needs an integer"},
      {"cluster_gap_cells", "99999999999", "out of the range of an int"},
      {"min_leg_points", "-3", "must be >= 0"},
      {"min_leg_points", "99999999999999999999999", "non-negative integer"},
      {"max_samples", "many", "non-negative integer"},
      {"keep_indices", "maybe", "needs true or false"},
  };
  for (const auto& c : cases) {
    domus::ExtractionParams ex;
    domus::LevellingParams lv;
    const domus::Error e = error_of([&] { domus::set_param(ex, lv, c.name, c.text); });
    EXPECT_EQ(e.kind(), domus::ErrorKind::domain) << c.name << "=" << c.text;
    EXPECT_EQ(e.culprit(), c.name) << c.name << "=" << c.text;
    EXPECT_NE(std::string(e.what()).find(c.mention), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
  }
}

TEST(Params, ValuesOfTheWrongKindAreDomainErrors) {
  domus::ExtractionParams ex;
  domus::LevellingParams lv;
  const auto& cell = *domus::find_param("cell_m");
  const auto& gap = *domus::find_param("cluster_gap_cells");
  const auto& keep = *domus::find_param("keep_indices");
  domus::set_param_value(cell, ex, lv, 3LL);  // an integer is a number
  EXPECT_EQ(ex.cell_m, 3.0);
  EXPECT_EQ(error_of([&] { domus::set_param_value(cell, ex, lv, true); }).culprit(), "cell_m");
  EXPECT_EQ(error_of([&] { domus::set_param_value(cell, ex, lv, std::numeric_limits<double>::infinity()); }).culprit(),
            "cell_m");
  EXPECT_EQ(error_of([&] { domus::set_param_value(gap, ex, lv, 2.0); }).culprit(), "cluster_gap_cells");
  EXPECT_EQ(error_of([&] { domus::set_param_value(keep, ex, lv, 1LL); }).culprit(), "keep_indices");
  EXPECT_EQ(ex.cell_m, 3.0);  // failed sets change nothing
  EXPECT_EQ(ex.cluster_gap_cells, domus::ExtractionParams{}.cluster_gap_cells);
  EXPECT_TRUE(ex.keep_indices);
}

TEST(Params, FormatValue) {
  EXPECT_EQ(domus::format_param_value(0.1), "0.1");
  EXPECT_EQ(domus::format_param_value(300LL), "300");
  EXPECT_EQ(domus::format_param_value(false), "false");
}
