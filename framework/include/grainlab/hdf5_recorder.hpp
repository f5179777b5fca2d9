#pragma once
// results.h5 writer: the Recorder sinks see, plus run metadata and particle snapshots
// (with an XDMF companion for ParaView). Layout: docs/results.md.
// Not thread-safe: one thread (the scheduler's) writes. Errors throw RunError.
#include <memory>
#include <string>

#include "grainlab/params.hpp"
#include "grainlab/recorder.hpp"

namespace grainlab {

struct SimState;

// Who wrote an existing results.h5: /meta's run_id (a random id given when the file was
// created, kept by every resume into it) and the experiment's name ("" where absent).
struct ResultsIdentity {
  std::string run_id;
  std::string experiment;
};
ResultsIdentity read_results_identity(const std::string& file);

class Hdf5Recorder : public Recorder {
 public:
  // Creates (truncates) <dir>/results.h5; `append` reopens an existing file (restart).
  explicit Hdf5Recorder(const std::string& dir, bool append = false);
  ~Hdf5Recorder() override;
  void row(const std::string& group,
           const std::vector<std::pair<std::string, double>>& values) override;
  void array(const std::string& path, std::span<const double> data,
             const std::vector<std::size_t>& shape) override;
  void array_int(const std::string& path, std::span<const std::int64_t> data,
                 const std::vector<std::size_t>& shape) override;
  void attribute(const std::string& path, const std::string& key,
                 const std::string& value) override;
  void attribute(const std::string& path, const std::string& key, double value) override;
  void flush() override;

  // /meta: the resolved config (JSON text), grainlab version and git revision, plugins.
  void write_metadata(const json& resolved_config, const json& plugins);
  // /snapshots/<k>: particle positions, radii, velocities, ids (+ contact forces), and the
  // active fluid's cell fields under /snapshots/<k>/fluid (FluidSolver::write_fields of
  // s.fluid); also rewrites <dir>/snapshots.xdmf listing every snapshot as a time step.
  void snapshot(const SimState& s, const std::string& label);
  // Whether snapshots also carry the particle-wall contacts (/snapshots/<k>/wall_contacts,
  // outputs/snapshot_wall_contacts); off by default.
  void set_snapshot_wall_contacts(bool on);
  std::string path() const;
  // /meta/run_id of this file (checkpoints carry it: a resume refuses another run's file).
  std::string run_id() const;

  // Rows recorded so far in /series/<group> (in the file or buffered); 0 if absent.
  std::size_t series_rows(const std::string& group);
  // Names of every /series group in the file or buffered (sorted).
  std::vector<std::string> series_groups();
  // Drops the rows after the first `rows` of /series/<group>: a run resumed from a
  // checkpoint rewrites what the interrupted run recorded after that checkpoint.
  void truncate_series(const std::string& group, std::size_t rows);
  // Number of snapshots in the file (the next snapshot gets this index).
  std::size_t snapshot_count() const;
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grainlab
