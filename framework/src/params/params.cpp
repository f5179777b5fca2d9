// Parameter declarations at work: typed getters for plugins, validation with defaults for
// the loader, and the JSON-schema fragment for the committed schema.
#include "grainlab/params.hpp"

#include <cmath>
#include <cstdio>

#include "grainlab/errors.hpp"
#include "param_format.hpp"

namespace grainlab {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Number: return "number";
    case ParamType::Integer: return "integer";
    case ParamType::Bool: return "bool";
    case ParamType::String: return "string";
    case ParamType::NumberArray: return "number array";
    case ParamType::IntegerArray: return "integer array";
    case ParamType::Object: return "object";
  }
  return "?";
}

// ---- getters -------------------------------------------------------------------------

const json& Params::at(const std::string& k) const {
  if (!v_.is_object() || !v_.contains(k) || v_.at(k).is_null())
    throw InputError(ptr_ + "/" + k + ": missing parameter (the plugin reads it but it is not set)");
  return v_.at(k);
}

double Params::num(const std::string& k) const {
  const json& v = at(k);
  if (!v.is_number()) throw InputError(ptr_ + "/" + k + ": expected a number (got " + describe(v) + ")");
  return v.get<double>();
}

long long Params::integer(const std::string& k) const {
  const json& v = at(k);
  if (v.is_number_integer()) return v.get<long long>();
  if (v.is_number_float() && integral(v.get<double>())) return static_cast<long long>(v.get<double>());
  throw InputError(ptr_ + "/" + k + ": expected an integer (got " + describe(v) + ")");
}

bool Params::flag(const std::string& k) const {
  const json& v = at(k);
  if (!v.is_boolean()) throw InputError(ptr_ + "/" + k + ": expected true or false (got " + describe(v) + ")");
  return v.get<bool>();
}

std::string Params::str(const std::string& k) const {
  const json& v = at(k);
  if (!v.is_string()) throw InputError(ptr_ + "/" + k + ": expected a string (got " + describe(v) + ")");
  return v.get<std::string>();
}

std::vector<double> Params::nums(const std::string& k) const {
  const json& v = at(k);
  if (!v.is_array()) throw InputError(ptr_ + "/" + k + ": expected an array of numbers (got " + describe(v) + ")");
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number())
      throw InputError(ptr_ + "/" + k + "/" + std::to_string(i) + ": expected a number (got " + describe(v[i]) + ")");
    out.push_back(v[i].get<double>());
  }
  return out;
}

// ---- validation ----------------------------------------------------------------------
namespace {

// " in Pa" for numeric parameters with a unit, "" otherwise.
std::string in_unit(const ParamDecl& d) {
  bool numeric = d.type != ParamType::Bool && d.type != ParamType::String && d.type != ParamType::Object;
  return numeric && !d.unit.empty() && d.unit != "1" ? " in " + d.unit : "";
}

std::string bounds_text(const ParamDecl& d) {
  std::string s;
  if (d.min) s += std::string(d.exclusive_min ? "> " : ">= ") + fmt_num(*d.min);
  if (d.max) s += (s.empty() ? "<= " : " and <= ") + fmt_num(*d.max);
  return s;
}

// Checks one scalar against the declaration's element type and bounds. Integral floats are
// accepted for integers (1e6 is a fine step count) and stored back as integers.
void check_scalar(const ParamDecl& d, bool integer, json& v, const std::string& where,
                  std::vector<std::string>& errors) {
  if (!v.is_number()) {
    errors.push_back(where + ": expected " + (integer ? "an integer" : "a number") + in_unit(d) +
                     " (got " + describe(v) + ")");
    return;
  }
  if (integer && !v.is_number_integer()) {
    double x = v.get<double>();
    if (!integral(x)) {
      errors.push_back(where + ": expected an integer (got " + describe(v) + ")");
      return;
    }
    v = static_cast<long long>(x);
  }
  double x = v.get<double>();
  bool bad = (d.min && (d.exclusive_min ? !(x > *d.min) : !(x >= *d.min))) || (d.max && !(x <= *d.max));
  if (bad) errors.push_back(where + ": must be " + bounds_text(d) + " (got " + fmt_num(x) + ")");
}

void check_value(const ParamDecl& d, json& v, const std::string& where, std::vector<std::string>& errors) {
  switch (d.type) {
    case ParamType::Number: check_scalar(d, false, v, where, errors); break;
    case ParamType::Integer: check_scalar(d, true, v, where, errors); break;
    case ParamType::Bool:
      if (!v.is_boolean()) errors.push_back(where + ": expected true or false (got " + describe(v) + ")");
      break;
    case ParamType::String:
      if (!v.is_string()) {
        errors.push_back(where + ": expected a string (got " + describe(v) + ")");
      } else if (!d.choices.empty()) {
        auto s = v.get<std::string>();
        bool ok = false;
        for (auto& c : d.choices) ok = ok || c == s;
        if (!ok) errors.push_back(where + ": must be one of " + join_list(d.choices) + " (got \"" + s + "\")");
      }
      break;
    case ParamType::NumberArray:
    case ParamType::IntegerArray: {
      bool integer = d.type == ParamType::IntegerArray;
      if (!v.is_array()) {
        errors.push_back(where + ": expected an array of " + (integer ? "integers" : "numbers") +
                         " (got " + describe(v) + ")");
        break;
      }
      if (d.array_size && v.size() != *d.array_size) {
        errors.push_back(where + ": must have " + std::to_string(*d.array_size) + " elements (got " +
                         std::to_string(v.size()) + ")");
        break;
      }
      for (std::size_t i = 0; i < v.size(); ++i)
        check_scalar(d, integer, v[i], where + "/" + std::to_string(i), errors);
      break;
    }
    case ParamType::Object:
      if (!v.is_object()) errors.push_back(where + ": expected an object (got " + describe(v) + ")");
      break;
  }
}

}  // namespace

void validate_and_fill(const std::vector<ParamDecl>& decls, json& values, const std::string& pointer,
                       std::vector<std::string>& errors) {
  if (values.is_null()) values = json::object();
  if (!values.is_object()) {
    errors.push_back(pointer + ": expected an object of parameters (got " + describe(values) + ")");
    return;
  }
  std::vector<std::string> known;
  for (auto& d : decls) known.push_back(d.name);
  for (auto it = values.begin(); it != values.end(); ++it) {
    bool declared = false;
    for (auto& d : decls) declared = declared || d.name == it.key();
    if (!declared)
      errors.push_back(pointer + "/" + it.key() + ": unknown parameter; this plugin's parameters are " +
                       (known.empty() ? std::string("(none)") : join_list(known)));
  }
  for (auto& d : decls) {
    std::string where = pointer + "/" + d.name;
    if (!values.contains(d.name) || values[d.name].is_null()) {
      if (d.required()) {
        errors.push_back(where + ": missing required parameter; expected " + std::string(to_string(d.type)) +
                         in_unit(d) + " (" + d.doc + ")");
        continue;
      }
      values[d.name] = d.default_value;  // recorded in the resolved config
      continue;
    }
    check_value(d, values[d.name], where, errors);
  }
}

// ---- schema --------------------------------------------------------------------------
namespace {
json scalar_schema(const ParamDecl& d, bool integer) {
  json s = {{"type", integer ? "integer" : "number"}};
  if (d.min) s[d.exclusive_min ? "exclusiveMinimum" : "minimum"] = *d.min;
  if (d.max) s["maximum"] = *d.max;
  return s;
}
}  // namespace

json params_schema(const std::vector<ParamDecl>& decls) {
  json props = json::object();
  json required = json::array();
  for (auto& d : decls) {
    json s;
    switch (d.type) {
      case ParamType::Number: s = scalar_schema(d, false); break;
      case ParamType::Integer: s = scalar_schema(d, true); break;
      case ParamType::Bool: s = {{"type", "boolean"}}; break;
      case ParamType::String:
        s = {{"type", "string"}};
        if (!d.choices.empty()) s["enum"] = d.choices;
        break;
      case ParamType::NumberArray:
      case ParamType::IntegerArray:
        s = {{"type", "array"}, {"items", scalar_schema(d, d.type == ParamType::IntegerArray)}};
        if (d.array_size) s["minItems"] = s["maxItems"] = *d.array_size;
        break;
      case ParamType::Object: s = {{"type", "object"}}; break;
    }
    s["description"] = d.doc + " [" + unit_text(d) + "]";
    if (d.required()) required.push_back(d.name);
    else s["default"] = d.default_value;
    props[d.name] = std::move(s);
  }
  json out = {{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
  if (!required.empty()) out["required"] = required;
  return out;
}

}  // namespace grainlab
