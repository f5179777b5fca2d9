// Parameter declarations: typed getters, validation with defaults, schema fragments.
#include <gtest/gtest.h>

#include <grainlab/errors.hpp>
#include <grainlab/params.hpp>

using namespace grainlab;

namespace {
std::vector<ParamDecl> decls() {
  return {P("mu_s", ParamType::Number, "1", "friction").def(0.6).min(0),
          P("dt", ParamType::Number, "s", "step").min(0, true),
          P("n", ParamType::Integer, "1", "count").def(3).min(1).max(100),
          P("on", ParamType::Bool, "", "switch").def(true),
          P("mode", ParamType::String, "", "mode").def("a").choices({"a", "b"}),
          P("v", ParamType::NumberArray, "m", "vector").def(json::array({0, 0, 0})).size(3).min(-1).max(1),
          P("cells", ParamType::IntegerArray, "1", "cells").def(json::array({4})).min(1),
          P("o", ParamType::Object, "", "free").def(json::object())};
}

bool has_message(const std::vector<std::string>& errs, const std::string& start, const std::string& part) {
  for (auto& e : errs)
    if (e.rfind(start, 0) == 0 && e.find(part) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(Params, ToString) {
  EXPECT_STREQ(to_string(ParamType::Number), "number");
  EXPECT_STREQ(to_string(ParamType::IntegerArray), "integer array");
}

TEST(Params, GettersNameThePointerAndKey) {
  Params p(json{{"x", 2}, {"s", "txt"}, {"b", true}, {"a", {1, 2.5}}, {"big", 1e6}}, "/components/3/params");
  EXPECT_DOUBLE_EQ(p.num("x"), 2.0);  // an integer is a fine number
  EXPECT_EQ(p.integer("big"), 1000000);  // integral floats are integers
  EXPECT_EQ(p.str("s"), "txt");
  EXPECT_TRUE(p.flag("b"));
  EXPECT_EQ(p.nums("a"), (std::vector<double>{1, 2.5}));
  EXPECT_TRUE(p.has("x"));
  EXPECT_FALSE(p.has("y"));
  try {
    p.num("s");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/components/3/params/s: expected a number"), std::string::npos) << e.what();
  }
  try {
    p.num("missing");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/components/3/params/missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.integer("a"), InputError);
  EXPECT_THROW(p.flag("x"), InputError);
  EXPECT_THROW(p.nums("x"), InputError);
}

TEST(Params, FillsDefaultsAndKeepsGivenValues) {
  json v = {{"dt", 1e-6}, {"n", 7}};
  std::vector<std::string> errs;
  validate_and_fill(decls(), v, "/p", errs);
  EXPECT_TRUE(errs.empty()) << errs.front();
  EXPECT_EQ(v["mu_s"], 0.6);
  EXPECT_EQ(v["n"], 7);
  EXPECT_EQ(v["mode"], "a");
  EXPECT_EQ(v["v"], json::array({0, 0, 0}));
  EXPECT_EQ(v["o"], json::object());
  EXPECT_EQ(v.size(), 8u);
}

TEST(Params, ReportsEveryProblemWithPointer) {
  json v = {{"mu_s", -1}, {"n", 2.5}, {"on", "yes"}, {"mode", "c"}, {"v", {0, 2, 0}},
            {"cells", {0, 1.5}}, {"o", 3}, {"zeta", 1}};
  std::vector<std::string> errs;
  validate_and_fill(decls(), v, "/components/3/params", errs);
  EXPECT_TRUE(has_message(errs, "/components/3/params/mu_s:", "must be >= 0 (got -1)"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/dt:", "missing required parameter"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/n:", "expected an integer"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/on:", "expected true or false"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/mode:", "must be one of a, b"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/v/1:", "must be >= -1 and <= 1 (got 2)"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/cells/0:", "must be >= 1"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/cells/1:", "expected an integer"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/o:", "expected an object"));
  EXPECT_TRUE(has_message(errs, "/components/3/params/zeta:", "unknown parameter"));
  EXPECT_EQ(errs.size(), 10u);
  for (auto& e : errs) std::cout << "  " << e << "\n";
}

TEST(Params, BoundsInclusiveAndExclusive) {
  std::vector<std::string> errs;
  json a = {{"dt", 0}, {"mu_s", 0}};  // dt > 0 strictly; mu_s >= 0 inclusive
  validate_and_fill(decls(), a, "/p", errs);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0], "/p/dt: must be > 0 (got 0)");
  errs.clear();
  json b = {{"dt", 1}, {"v", {1, 2}}};
  validate_and_fill(decls(), b, "/p", errs);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0], "/p/v: must have 3 elements (got 2)");
}

TEST(Params, IntegralFloatBecomesInteger) {
  std::vector<std::string> errs;
  json v = {{"dt", 1}, {"n", 50.0}};
  validate_and_fill(decls(), v, "/p", errs);
  EXPECT_TRUE(errs.empty());
  EXPECT_TRUE(v["n"].is_number_integer());
}

TEST(Params, NotAnObject) {
  std::vector<std::string> errs;
  json v = json::array();
  validate_and_fill(decls(), v, "/components/0/params", errs);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("/components/0/params: expected an object"), std::string::npos);
}

TEST(Params, SchemaFragment) {
  json s = params_schema(decls());
  EXPECT_EQ(s["type"], "object");
  EXPECT_EQ(s["additionalProperties"], false);
  EXPECT_EQ(s["required"], json::array({"dt"}));
  EXPECT_EQ(s["properties"]["dt"]["exclusiveMinimum"], 0.0);
  EXPECT_EQ(s["properties"]["mu_s"]["minimum"], 0.0);
  EXPECT_EQ(s["properties"]["mu_s"]["default"], 0.6);
  EXPECT_EQ(s["properties"]["n"]["type"], "integer");
  EXPECT_EQ(s["properties"]["mode"]["enum"], json::array({"a", "b"}));
  EXPECT_EQ(s["properties"]["v"]["minItems"], 3);
  EXPECT_EQ(s["properties"]["v"]["items"]["maximum"], 1.0);
  EXPECT_EQ(s["properties"]["cells"]["items"]["type"], "integer");
  EXPECT_EQ(s["properties"]["on"]["type"], "boolean");
}
