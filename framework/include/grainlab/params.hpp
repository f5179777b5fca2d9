#pragma once
// A plugin's parameter declaration: written once, it feeds validation, the JSON schema,
// `grainlab plugins` listings and the docs.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace grainlab {

using json = nlohmann::json;

enum class ParamType { Number, Integer, Bool, String, NumberArray, IntegerArray, Object };

const char* to_string(ParamType);

struct ParamDecl {
  std::string name;
  ParamType type = ParamType::Number;
  std::string unit;                 // SI unit, "" or "1" for dimensionless
  json default_value;               // null: required
  std::optional<double> min, max;   // inclusive bounds for numbers (each element of arrays)
  bool exclusive_min = false;       // min is a strict bound
  std::vector<std::string> choices; // allowed values for strings (empty: any)
  std::string doc;                  // one line
  std::optional<std::size_t> array_size;  // fixed length for arrays
  bool required() const { return default_value.is_null(); }
};

// Small builder so declarations read like a table.
struct P {
  ParamDecl d;
  P(std::string name, ParamType t, std::string unit, std::string doc) {
    d.name = std::move(name); d.type = t; d.unit = std::move(unit); d.doc = std::move(doc);
  }
  P& def(json v) { d.default_value = std::move(v); return *this; }
  P& min(double v, bool exclusive = false) { d.min = v; d.exclusive_min = exclusive; return *this; }
  P& max(double v) { d.max = v; return *this; }
  P& choices(std::vector<std::string> c) { d.choices = std::move(c); return *this; }
  P& size(std::size_t n) { d.array_size = n; return *this; }
  operator ParamDecl() const { return d; }
};

// Resolved parameter values of one component (defaults already filled by the loader).
class Params {
 public:
  Params() = default;
  Params(json values, std::string pointer) : v_(std::move(values)), ptr_(std::move(pointer)) {}
  double num(const std::string& k) const;
  long long integer(const std::string& k) const;
  bool flag(const std::string& k) const;
  std::string str(const std::string& k) const;
  std::vector<double> nums(const std::string& k) const;
  bool has(const std::string& k) const { return v_.contains(k) && !v_.at(k).is_null(); }
  const json& raw() const { return v_; }
  const std::string& pointer() const { return ptr_; }  // e.g. /components/3/params
 private:
  const json& at(const std::string& k) const;
  json v_ = json::object();
  std::string ptr_;
};

// Checks `values` against `decls`, fills defaults in place, and appends one message per
// problem: "<pointer>/<name>: <what is wrong>; <what is expected>". Unknown keys are errors.
void validate_and_fill(const std::vector<ParamDecl>& decls, json& values,
                       const std::string& pointer, std::vector<std::string>& errors);

// JSON-schema fragment ({"type":"object","properties":...}) for a declaration list.
json params_schema(const std::vector<ParamDecl>& decls);

}  // namespace grainlab
