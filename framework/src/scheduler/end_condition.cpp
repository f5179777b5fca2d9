#include "end_condition.hpp"

#include "grainlab/number_text.hpp"

#include <algorithm>
#include <memory>

#include "grainlab/errors.hpp"

namespace grainlab::detail {

EndCondition parse_end_condition(const json& u, const std::string& ptr) {
  if (!u.is_object() || u.empty())
    throw InputError(ptr + ": expected one of {\"steps\": N}, {\"time\": T}, "
                     "{\"metric\": name, \"above\"|\"below\": v}, {\"any\": [...]}, {\"all\": [...]}");
  EndCondition c;
  if (u.contains("steps")) {
    const auto n = u.at("steps").get<std::int64_t>();
    c.done = [n](const SimState& s, double) { return s.stage_step >= n; };
    c.progress = [n](const SimState& s, double) { return n > 0 ? double(s.stage_step) / n : 1.0; };
    c.text = std::to_string(n) + " steps";
    c.bounded = true;
  } else if (u.contains("time")) {
    const double t = u.at("time").get<double>();
    c.done = [t](const SimState&, double st) { return st >= t * (1 - 1e-12); };
    c.progress = [t](const SimState&, double st) { return t > 0 ? st / t : 1.0; };
    c.text = "stage time " + number_text(t) + " s";
    c.bounded = true;
  } else if (u.contains("metric")) {
    const std::string m = u.at("metric").get<std::string>();
    const bool above = u.contains("above");
    if (above == u.contains("below"))
      throw InputError(ptr + ": a metric condition needs exactly one of \"above\" or \"below\"");
    const double v = u.at(above ? "above" : "below").get<double>();
    const auto min_steps = u.value("min_steps", std::int64_t(0));
    auto start = std::make_shared<double>(0.0);
    auto started = std::make_shared<bool>(false);
    c.done = [=](const SimState& s, double) {
      if (s.stage_step < min_steps) return false;
      auto it = s.metrics.find(m);
      if (it == s.metrics.end()) return false;
      return above ? it->second >= v : it->second <= v;
    };
    c.progress = [=](const SimState& s, double) {
      auto it = s.metrics.find(m);
      if (it == s.metrics.end()) return -1.0;
      if (!*started) { *start = it->second; *started = true; }
      const double span = v - *start;
      if (span == 0) return 1.0;
      return std::clamp((it->second - *start) / span, 0.0, 1.0);
    };
    c.text = m + (above ? " >= " : " <= ") + number_text(v);
    c.metrics.emplace_back(m, ptr + "/metric");
  } else if (u.contains("any") || u.contains("all")) {
    const bool any = u.contains("any");
    const json& list = u.at(any ? "any" : "all");
    // Nesting is bounded and the parts are shared, not copied into each closure: copies
    // doubled the memory per level (depth 22 took 2 GB).
    constexpr int kMaxDepth = 16;
    if (std::count(ptr.begin(), ptr.end(), '/') > 2 * kMaxDepth + 3)
      throw InputError(ptr + ": end conditions nested more than " + std::to_string(kMaxDepth) +
                       " levels deep; flatten the any/all");
    auto shared = std::make_shared<std::vector<EndCondition>>();
    for (std::size_t k = 0; k < list.size(); ++k)
      shared->push_back(parse_end_condition(list[k], ptr + (any ? "/any/" : "/all/") + std::to_string(k)));
    const std::vector<EndCondition>& parts = *shared;
    c.done = [shared, any](const SimState& s, double t) {
      for (auto& p : *shared) {
        const bool d = p.done(s, t);
        if (any && d) return true;
        if (!any && !d) return false;
      }
      return !any;
    };
    c.progress = [shared, any](const SimState& s, double t) {
      double best = any ? -1.0 : 2.0;
      for (auto& p : *shared) {
        const double f = p.progress(s, t);
        best = any ? std::max(best, f) : std::min(best, f);
      }
      return best > 1.5 ? -1.0 : best;
    };
    c.bounded = !any;
    for (auto& p : parts) {
      c.text += (c.text.empty() ? "" : (any ? " or " : " and ")) + p.text;
      c.metrics.insert(c.metrics.end(), p.metrics.begin(), p.metrics.end());
      c.bounded = any ? (c.bounded || p.bounded) : (c.bounded && p.bounded);
    }
  } else {
    throw InputError(ptr + ": unknown end condition; use steps, time, metric, any or all");
  }
  return c;
}

}  // namespace grainlab::detail
