#pragma once
// The run's named scalars ("axial_strain", "u", "I_uf", ...) with one writer each. The
// scheduler names the component that is running; a name written by a second component of
// the same stage stops the run (two writers make a metric mean whichever ran last). Used
// like a std::map<std::string, double>: metrics["q"] = v, metrics.find("q"), iteration.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace grainlab {

class Metrics {
 public:
  using Map = std::map<std::string, double>;
  class Handle;

  // What metrics[k] returns: reads as the value, and an assignment is a write by the
  // current writer.
  class Ref {
   public:
    Ref(Metrics& m, const std::string& k) : m_(m), k_(k) {}
    Ref& operator=(double v) { m_.write(k_, v); return *this; }
    Ref& operator=(const Ref& o) { return *this = double(o); }
    Ref& operator+=(double v) { return *this = double(*this) + v; }
    operator double() const { return m_.get(k_); }
    // this metric as a Handle, for the current writer
    Handle claim();
   private:
    Metrics& m_;
    std::string k_;
  };

  // A metric written at every step (the scheduler's own, metrics["time"].claim()): the
  // writer is checked once, as a write by the current writer is, and then each set() is
  // a store. (A write through metrics["..."] looks the name up twice and copies it: 57 of
  // them, the scheduler's for five walls, took 3.7 us a bench step.) After clear(),
  // assign() or new_stage() it finds its value again and is checked again.
  class Handle {
   public:
    Handle() = default;
    void set(double v) { value() = v; }
    void add(double v) { value() += v; }

   private:
    friend class Metrics;
    Handle(Metrics& m, std::string k, int writer) : m_(&m), k_(std::move(k)), writer_(writer) {}
    double& value() {
      if (!v_ || seen_ != m_->generation_) {
        v_ = &m_->take(k_, writer_);
        seen_ = m_->generation_;
      }
      return *v_;
    }
    Metrics* m_ = nullptr;
    std::string k_;
    int writer_ = -1;
    double* v_ = nullptr;  // the map's node: stable while no value is erased
    std::uint64_t seen_ = 0;
  };

  Ref operator[](const std::string& k) { return Ref(*this, k); }
  Map::const_iterator find(const std::string& k) const { return values_.find(k); }
  Map::const_iterator begin() const { return values_.begin(); }
  Map::const_iterator end() const { return values_.end(); }
  std::size_t count(const std::string& k) const { return values_.count(k); }
  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  double at(const std::string& k) const { return values_.at(k); }
  const Map& values() const { return values_; }
  void clear() { values_.clear(); writers_.clear(); ++generation_; }
  void emplace(const std::string& k, double v) { values_.emplace(k, v); }
  // Replaces every value (a checkpoint's), forgetting the writers.
  void assign(Map m) { values_ = std::move(m); writers_.clear(); ++generation_; }

  // Who writes from now on (a component's id; "" stops checking, as outside a run), and
  // the start of a new stage (each stage has its own writers).
  void set_writer(const std::string& who);
  void new_stage() { writers_.clear(); ++generation_; }

 private:
  void write(const std::string& k, double v);
  double get(const std::string& k) const;
  // k's value, made if new, after the writer check of a write by `writer`
  double& take(const std::string& k, int writer);
  void check_writer(const std::string& k, int writer);
  std::uint64_t generation_ = 1;  // changes where Handles must look again
  Map values_;
  std::unordered_map<std::string, int> writers_;  // metric -> index into names_
  std::vector<std::string> names_;
  int current_ = -1;
};

inline Metrics::Handle Metrics::Ref::claim() { return Handle(m_, k_, m_.current_); }

}  // namespace grainlab
