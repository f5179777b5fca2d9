#pragma once
// Hdf5Recorder's private state, shared by the series/array/metadata code
// (hdf5_recorder.cpp) and the snapshot code (hdf5_snapshot.cpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/hdf5_recorder.hpp"
#include "hdf5_util.hpp"

namespace grainlab {

struct SimState;

// Rows are buffered and written in blocks of this many (also the dataset chunk length):
// one HDF5 write per block instead of one per row.
inline constexpr std::size_t kSeriesChunkRows = 256;

// One time-series group /series/<name>: one extendable float64 dataset per column.
struct SeriesBuffer {
  std::string name;                  // group name below /series
  std::vector<std::string> columns;  // fixed by the first row
  std::vector<h5::Handle> datasets;  // open, one per column
  std::vector<double> pending;       // buffered rows, row-major (rows x columns)
  hsize_t written = 0;               // rows already in the file
  std::size_t pending_rows() const { return columns.empty() ? 0 : pending.size() / columns.size(); }
};

// What the XDMF index needs to know about one snapshot.
struct SnapshotRecord {
  std::string group;  // "00003"
  double time = 0;
  std::string label;
  std::size_t particles = 0;
  std::size_t contacts = 0;
  long wall_contacts = -1;  // rows of /snapshots/<k>/wall_contacts; -1: not recorded
  // /snapshots/<k>/fluid (docs/results.md), when a fluid wrote its cell fields: node counts
  // per axis (x, y, z) and the cell-centred datasets below fluid/cells with their shapes
  // ({nz, ny, nx} scalars, {nz, ny, nx, 3} vectors).
  bool fluid = false;
  std::size_t fluid_nodes[3] = {0, 0, 0};
  std::vector<std::pair<std::string, std::vector<std::size_t>>> fluid_cells;
};

// 32 hex digits from the system's random source: a results file's run id.
std::string new_run_id();

// Fills r.fluid* from the file's /snapshots/<r.group>/fluid (absent: r.fluid = false).
// Throws RunError naming the dataset when the group does not follow docs/results.md.
void read_fluid_record(hid_t file, SnapshotRecord& r);

// Writes /snapshots/<k>/wall_contacts under `base` from s.pw (hdf5_wall_contacts.cpp);
// returns its rows.
std::size_t write_wall_contacts(hid_t file, const std::string& base, const SimState& s);

// Rewrites <dir>/snapshots.xdmf (atomically: temp file + rename) listing every snapshot.
// snapshots.xdmf over `snapshots` (the complete ones, in index order), which only grow
// between two calls: each call appends the new steps (xdmf_writer.cpp).
class XdmfIndex {
 public:
  void write(const std::string& dir, const std::string& h5_name, const std::vector<SnapshotRecord>& snapshots);

 private:
  std::size_t written_ = 0;  // steps in the file
  std::size_t body_end_ = 0; // byte offset of the footer
};

struct Hdf5Recorder::Impl {
  std::string dir;
  std::string file_path;
  std::string run_id;  // /meta/run_id
  h5::Handle file;  // declared first: destroyed after every dataset below
  std::map<std::string, SeriesBuffer> series;
  std::vector<SnapshotRecord> snapshots;  // complete snapshots, in index order
  std::size_t next_snapshot = 0;           // index of the next one
  XdmfIndex xdmf;                          // snapshots.xdmf over `snapshots`
  bool wall_contacts = false;              // snapshots carry the wall contacts

  // The series for `group`, created on its first row (or reopened from an appended file).
  SeriesBuffer& series_for(const std::string& group,
                           const std::vector<std::pair<std::string, double>>& values);
  // Reopens /series/<group> of an existing file; nullptr when the file has no such group.
  SeriesBuffer* reopen_series(const std::string& group);
  void write_pending(SeriesBuffer& s);
  // Buffers to the file, then H5Fflush: the on-disk file is consistent afterwards.
  void sync();
  // Space for a write of about `bytes` allocated past the file's end before HDF5 writes any
  // of it (hdf5_space.cpp); OutputError when there is none. `trim` gives back what the last
  // write did not use. After a failed write the recorder refuses every other one.
  void reserve(std::uint64_t bytes, const std::string& what);
  void trim();
  // A write HDF5 could make only in part (OutputError from inside it): the file is left as
  // of its last flush, and HDF5 can no longer write to it (not at close, not at exit).
  [[noreturn]] void write_failed(const std::string& what, const std::string& cause);
  bool failed = false;
  // Runs a write: an OutputError from inside HDF5 goes through write_failed.
  template <class F>
  void guard(const std::string& what, F&& f) {
    try {
      f();
    } catch (const OutputError& e) {
      if (!failed) write_failed(what, e.what());
      throw;
    }
  }
  // Bytes the pending rows of every series take once written, with their chunks.
  std::uint64_t pending_bytes() const;
  // H5Fflush only: metadata of arrays/attributes just written reaches the file.
  void flush_file();
  void load_snapshot_records();
};

}  // namespace grainlab
