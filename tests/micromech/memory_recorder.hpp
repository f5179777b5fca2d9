#pragma once
// An in-memory Recorder for tests: rows per group, arrays and attributes per path.
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "grainlab/recorder.hpp"

namespace synth {

class MemoryRecorder : public grainlab::Recorder {
 public:
  using Row = std::vector<std::pair<std::string, double>>;
  struct Array {
    std::vector<double> data;
    std::vector<std::size_t> shape;
  };

  void row(const std::string& group, const Row& values) override {
    auto& rows = rows_[group];
    if (!rows.empty()) {  // the Recorder contract: the same columns in the same order
      if (rows.front().size() != values.size())
        throw std::logic_error("row '" + group + "': column count changed");
      for (std::size_t k = 0; k < values.size(); ++k)
        if (rows.front()[k].first != values[k].first)
          throw std::logic_error("row '" + group + "': column order changed");
    }
    rows.push_back(values);
  }
  void array(const std::string& path, std::span<const double> data,
             const std::vector<std::size_t>& shape) override {
    arrays_[path] = {std::vector<double>(data.begin(), data.end()), shape};
    ++writes_;
  }
  void array_int(const std::string& path, std::span<const std::int64_t> data,
                 const std::vector<std::size_t>& shape) override {
    arrays_[path] = {std::vector<double>(data.begin(), data.end()), shape};
    ++writes_;
  }
  void attribute(const std::string& path, const std::string& key,
                 const std::string& value) override {
    attrs_[path + "@" + key] = value;
  }
  void attribute(const std::string& path, const std::string& key, double value) override {
    attrs_[path + "@" + key] = value;
  }
  void flush() override {}

  const std::vector<Row>& rows(const std::string& g) const { return rows_.at(g); }
  bool has_rows(const std::string& g) const { return rows_.count(g) > 0; }
  double value(const std::string& g, std::size_t row, const std::string& col) const {
    for (auto& [k, v] : rows_.at(g).at(row))
      if (k == col) return v;
    throw std::out_of_range("no column '" + col + "' in group '" + g + "'");
  }
  bool has_array(const std::string& p) const { return arrays_.count(p) > 0; }
  const Array& array(const std::string& p) const { return arrays_.at(p); }
  double num_attr(const std::string& p, const std::string& k) const {
    return std::get<double>(attrs_.at(p + "@" + k));
  }
  std::string str_attr(const std::string& p, const std::string& k) const {
    return std::get<std::string>(attrs_.at(p + "@" + k));
  }
  std::size_t array_writes() const { return writes_; }

 private:
  std::map<std::string, std::vector<Row>> rows_;
  std::map<std::string, Array> arrays_;
  std::map<std::string, std::variant<double, std::string>> attrs_;
  std::size_t writes_ = 0;
};

}  // namespace synth
