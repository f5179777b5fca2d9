#include "grainlab/metrics.hpp"

#include "grainlab/errors.hpp"

namespace grainlab {

void Metrics::set_writer(const std::string& who) {
  if (who.empty()) { current_ = -1; return; }
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (names_[k] == who) { current_ = int(k); return; }
  names_.push_back(who);
  current_ = int(names_.size()) - 1;
}

void Metrics::write(const std::string& k, double v) {
  values_[k] = v;
  check_writer(k, current_);
}

void Metrics::check_writer(const std::string& k, int writer) {
  if (writer < 0) return;
  auto [it, fresh] = writers_.try_emplace(k, writer);
  if (!fresh && it->second != writer)
    throw InputError("metric '" + k + "' is written by both '" + names_[std::size_t(it->second)] +
                     "' and '" + names_[std::size_t(writer)] +
                     "' in this stage: one metric has one writer; leave one of them out of the "
                     "stage (docs/results.md lists each metric's writer)");
}

double& Metrics::take(const std::string& k, int writer) {
  double& v = values_[k];
  check_writer(k, writer);
  return v;
}

double Metrics::get(const std::string& k) const {
  auto it = values_.find(k);
  return it == values_.end() ? 0.0 : it->second;
}

}  // namespace grainlab
