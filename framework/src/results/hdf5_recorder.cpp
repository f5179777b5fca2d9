// results.h5: time series, arrays, attributes, run metadata, durability (flush).
// Layout and reading recipes: docs/results.md.
#include "grainlab/hdf5_recorder.hpp"
#include "grainlab/simd.hpp"
#include "grainlab/utc_time.hpp"

#include <set>

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numeric>

#include "grainlab/errors.hpp"
#include "grainlab/version.hpp"
#include "hdf5_impl.hpp"

namespace grainlab {

namespace fs = std::filesystem;

namespace {

std::string join(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (auto& x : v) s += (s.empty() ? "" : std::string(1, sep)) + x;
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    auto end = s.find(sep, start);
    if (end == std::string::npos) end = s.size();
    out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// File access: format low bound 1.8 (checksummed metadata, readable by any h5py) without the
// 1.10 superblock whose "open for writing" flag makes a killed run's file refuse to open
// until h5clear is run. File locking off so a running job's results can be read (plotted)
// between flushes.
h5::Handle file_access() {
  h5::Handle fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "file access properties"));
  h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "format bounds");
#if H5_VERSION_GE(1, 10, 7)
  h5::check(H5Pset_file_locking(fapl.get(), false, true), "file locking");
#endif
  return fapl;
}

std::string iso_time_utc() { return utc_time_text(); }

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string series_path(const std::string& group) { return "/series/" + group; }

}  // namespace

// ---------------------------------------------------------------------------- series

SeriesBuffer* Hdf5Recorder::Impl::reopen_series(const std::string& group) {
  const std::string gpath = series_path(group);
  if (!h5::exists(file.get(), gpath)) return nullptr;
  h5::Handle g = h5::require_group(file.get(), gpath);
  if (!h5::has_attr(g.get(), "columns"))
    throw RunError("results.h5: " + gpath + " has no 'columns' attribute; not a grainlab series");
  SeriesBuffer s;
  s.name = group;
  s.columns = split(h5::read_attr_string(g.get(), "columns"), ',');
  hsize_t rows = std::numeric_limits<hsize_t>::max();
  for (auto& c : s.columns) {
    const std::string dpath = gpath + "/" + c;
    s.datasets.emplace_back(h5::check_id(H5Dopen2(file.get(), dpath.c_str(), H5P_DEFAULT),
                                         "open " + dpath));
    rows = std::min(rows, h5::dataset_dims(file.get(), dpath).at(0));
  }
  // A run killed inside a block write may leave columns of unequal length: keep the rows
  // every column has.
  for (auto& d : s.datasets) h5::check(H5Dset_extent(d.get(), &rows), "trim " + gpath);
  s.written = rows;
  return &series.emplace(group, std::move(s)).first->second;
}

SeriesBuffer& Hdf5Recorder::Impl::series_for(
    const std::string& group, const std::vector<std::pair<std::string, double>>& values) {
  auto it = series.find(group);
  SeriesBuffer* s = it != series.end() ? &it->second : reopen_series(group);
  if (!s) {
    if (values.empty())
      throw RunError("results.h5: first row of " + series_path(group) + " has no columns");
    SeriesBuffer fresh;
    fresh.name = group;
    for (auto& [name, v] : values) {
      if (name.empty() || name.find_first_of("/,") != std::string::npos)
        throw RunError("results.h5: column name '" + name + "' in " + series_path(group) +
                       " must be non-empty without '/' or ','");
      if (std::find(fresh.columns.begin(), fresh.columns.end(), name) != fresh.columns.end())
        throw RunError("results.h5: column '" + name + "' appears twice in " + series_path(group));
      fresh.columns.push_back(name);
    }
    const std::string gpath = series_path(group);
    h5::Handle g = h5::require_group(file.get(), gpath);
    h5::write_attr(g.get(), "columns", join(fresh.columns, ','));
    hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = kSeriesChunkRows;
    h5::Handle space(h5::check_id(H5Screate_simple(1, &zero, &unlimited), "series space"));
    h5::Handle dcpl(h5::check_id(H5Pcreate(H5P_DATASET_CREATE), "series properties"));
    h5::check(H5Pset_chunk(dcpl.get(), 1, &chunk), "series chunking");
    for (auto& c : fresh.columns) {
      const std::string dpath = gpath + "/" + c;
      fresh.datasets.emplace_back(h5::check_id(
          H5Dcreate2(g.get(), c.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                     H5P_DEFAULT),
          "create " + dpath));
    }
    s = &series.emplace(group, std::move(fresh)).first->second;
  }
  // Every row of a group has the same columns in the same order (a sink bug otherwise).
  if (!values.empty()) {
    bool same = values.size() == s->columns.size();
    for (std::size_t k = 0; same && k < values.size(); ++k) same = values[k].first == s->columns[k];
    if (!same) {
      std::vector<std::string> got;
      for (auto& v : values) got.push_back(v.first);
      throw RunError("results.h5: row for " + series_path(group) + " has columns [" +
                     join(got, ',') + "], earlier rows had [" + join(s->columns, ',') +
                     "]: every row of a group needs the same columns in the same order");
    }
  }
  return *s;
}

void Hdf5Recorder::Impl::write_pending(SeriesBuffer& s) {
  const hsize_t n = s.pending_rows();
  if (n == 0) return;
  const std::size_t ncol = s.columns.size();
  const hsize_t new_rows = s.written + n;
  std::vector<double> column(n);
  h5::Handle mem(h5::check_id(H5Screate_simple(1, &n, nullptr), "row block space"));
  for (std::size_t c = 0; c < ncol; ++c) {
    const std::string what = "append to " + series_path(s.name) + "/" + s.columns[c];
    for (hsize_t r = 0; r < n; ++r) column[r] = s.pending[r * ncol + c];
    hid_t d = s.datasets[c].get();
    h5::check(H5Dset_extent(d, &new_rows), what);
    h5::Handle fspace(h5::check_id(H5Dget_space(d), what));
    h5::check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &s.written, nullptr, &n, nullptr),
              what);
    h5::check(H5Dwrite(d, H5T_NATIVE_DOUBLE, mem.get(), fspace.get(), H5P_DEFAULT, column.data()),
              what);
  }
  s.written = new_rows;
  s.pending.clear();
}

void Hdf5Recorder::Impl::flush_file() {
  h5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flush");
  trim();
}

void Hdf5Recorder::Impl::sync() {
  const std::uint64_t bytes = pending_bytes();
  if (bytes > 0 || failed) reserve(bytes, "the rows of the series");
  guard("the rows of the series", [&] {
    for (auto& [name, s] : series) write_pending(s);
    flush_file();
  });
}

// ---------------------------------------------------------------------------- recorder

Hdf5Recorder::Hdf5Recorder(const std::string& dir, bool append) : impl_(std::make_unique<Impl>()) {
  h5::QuietErrors quiet;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create results directory '" + dir + "': " + ec.message());
  impl_->dir = dir;
  impl_->file_path = (fs::path(dir) / "results.h5").string();
  h5::Handle fapl = file_access();
  if (append) {
    if (!fs::exists(impl_->file_path))
      throw RunError("cannot append to " + impl_->file_path + ": no such file");
    impl_->file = h5::Handle(h5::check_id(
        H5Fopen(impl_->file_path.c_str(), H5F_ACC_RDWR, fapl.get()), "open " + impl_->file_path));
    impl_->load_snapshot_records();
  } else {
    impl_->file = h5::Handle(h5::check_id(
        H5Fcreate(impl_->file_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
        "create " + impl_->file_path));
    // A snapshots.xdmf left by an earlier run in this directory points at datasets the new
    // file does not have.
    fs::remove(fs::path(dir) / "snapshots.xdmf", ec);
  }
  h5::require_group(impl_->file.get(), "/series");
  // The file's run id: a new file (or one from before run ids) gets one.
  h5::Handle meta = h5::require_group(impl_->file.get(), "/meta");
  if (h5::has_attr(meta.get(), "run_id")) impl_->run_id = h5::read_attr_string(meta.get(), "run_id");
  if (impl_->run_id.empty()) {
    impl_->run_id = new_run_id();
    h5::write_attr(meta.get(), "run_id", impl_->run_id);
  }
  impl_->sync();
}

Hdf5Recorder::~Hdf5Recorder() {
  if (!impl_ || !impl_->file.valid()) return;
  h5::QuietErrors quiet;  // also over the closes below, after a failed write
  if (impl_->failed) {  // the file stays as of its last flush (hdf5_space.cpp)
    impl_->series.clear();
    return;
  }
  try {
    impl_->sync();
  } catch (const std::exception& e) {
    std::cerr << "grainlab: could not flush " << impl_->file_path << ": " << e.what() << "\n";
  }
  impl_->series.clear();  // close datasets before the file
}

std::string Hdf5Recorder::path() const { return impl_->file_path; }
std::string Hdf5Recorder::run_id() const { return impl_->run_id; }

void Hdf5Recorder::row(const std::string& group,
                       const std::vector<std::pair<std::string, double>>& values) {
  h5::QuietErrors quiet;
  if (impl_->failed) impl_->reserve(0, series_path(group));  // refuses, naming the earlier failure
  SeriesBuffer* s = nullptr;
  impl_->guard(series_path(group), [&] { s = &impl_->series_for(group, values); });
  for (auto& [name, v] : values) s->pending.push_back(v);
  // A full block goes to the file at once, followed by a flush, so the file on disk is
  // consistent except during that short write.
  if (s->pending_rows() >= kSeriesChunkRows) impl_->sync();
}

std::size_t Hdf5Recorder::series_rows(const std::string& group) {
  h5::QuietErrors quiet;
  auto it = impl_->series.find(group);
  SeriesBuffer* s = it != impl_->series.end() ? &it->second : impl_->reopen_series(group);
  return s ? static_cast<std::size_t>(s->written) + s->pending_rows() : 0;
}

namespace {
herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::set<std::string>*>(out)->insert(name);
  return 0;
}
}  // namespace

std::vector<std::string> Hdf5Recorder::series_groups() {
  h5::QuietErrors quiet;
  std::set<std::string> names;
  for (const auto& [g, _] : impl_->series) names.insert(g);
  if (H5Lexists(impl_->file.get(), "/series", H5P_DEFAULT) > 0) {
    hid_t g = H5Gopen2(impl_->file.get(), "/series", H5P_DEFAULT);
    if (g >= 0) {
      H5Literate(g, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, collect_link_name, &names);
      H5Gclose(g);
    }
  }
  return {names.begin(), names.end()};
}

void Hdf5Recorder::truncate_series(const std::string& group, std::size_t rows) {
  h5::QuietErrors quiet;
  auto it = impl_->series.find(group);
  SeriesBuffer* s = it != impl_->series.end() ? &it->second : impl_->reopen_series(group);
  if (!s) {
    if (rows == 0) return;
    throw RunError("results.h5: cannot keep " + std::to_string(rows) + " rows of " +
                   series_path(group) + ": no such series");
  }
  const std::size_t have = static_cast<std::size_t>(s->written) + s->pending_rows();
  if (rows > have)
    throw RunError("results.h5: cannot keep " + std::to_string(rows) + " rows of " +
                   series_path(group) + ": it has only " + std::to_string(have));
  if (rows >= s->written) {  // only buffered rows go
    s->pending.resize((rows - s->written) * s->columns.size());
  } else {
    s->pending.clear();
    hsize_t n = rows;
    for (auto& d : s->datasets) h5::check(H5Dset_extent(d.get(), &n), "truncate " + series_path(group));
    s->written = n;
  }
  impl_->sync();
}

void Hdf5Recorder::array(const std::string& path, std::span<const double> data,
                         const std::vector<std::size_t>& shape) {
  h5::QuietErrors quiet;
  std::size_t count = std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
  if (count != data.size())
    throw RunError("results.h5: " + path + ": shape holds " + std::to_string(count) +
                   " values but " + std::to_string(data.size()) + " were given");
  impl_->reserve(data.size() * sizeof(double), path);
  impl_->guard(path, [&] {
    h5::write_dataset(impl_->file.get(), path, H5T_NATIVE_DOUBLE, data.data(), shape);
    impl_->flush_file();
  });
}

void Hdf5Recorder::array_int(const std::string& path, std::span<const std::int64_t> data,
                             const std::vector<std::size_t>& shape) {
  h5::QuietErrors quiet;
  std::size_t count = std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
  if (count != data.size())
    throw RunError("results.h5: " + path + ": shape holds " + std::to_string(count) +
                   " values but " + std::to_string(data.size()) + " were given");
  impl_->reserve(data.size() * sizeof(std::int64_t), path);
  impl_->guard(path, [&] {
    h5::write_dataset(impl_->file.get(), path, H5T_NATIVE_INT64, data.data(), shape);
    impl_->flush_file();
  });
}

void Hdf5Recorder::attribute(const std::string& path, const std::string& key,
                             const std::string& value) {
  h5::QuietErrors quiet;
  impl_->reserve(value.size(), path + " " + key);
  impl_->guard(path + " " + key, [&] {
    h5::Handle obj = h5::require_object(impl_->file.get(), path);
    h5::write_attr(obj.get(), key, value);
    impl_->flush_file();
  });
}

void Hdf5Recorder::attribute(const std::string& path, const std::string& key, double value) {
  h5::QuietErrors quiet;
  impl_->reserve(sizeof value, path + " " + key);
  impl_->guard(path + " " + key, [&] {
    h5::Handle obj = h5::require_object(impl_->file.get(), path);
    h5::write_attr(obj.get(), key, value);
    impl_->flush_file();
  });
}

void Hdf5Recorder::flush() {
  h5::QuietErrors quiet;
  impl_->sync();
}

void Hdf5Recorder::write_metadata(const json& resolved_config, const json& plugins) {
  h5::QuietErrors quiet;
  const std::string config_text = resolved_config.dump(2), plugins_text = plugins.dump(2);
  impl_->reserve(config_text.size() + plugins_text.size(), "/meta");
  impl_->guard("/meta", [&] {
  h5::Handle meta = h5::require_group(impl_->file.get(), "/meta");
  h5::write_attr(meta.get(), "layout_version", std::int64_t{1});
  h5::write_attr(meta.get(), "grainlab_version", std::string(kVersion));
  h5::write_attr(meta.get(), "git_revision", std::string(git_revision()));
  h5::write_attr(meta.get(), "config_json", config_text);
  h5::write_attr(meta.get(), "plugins_json", plugins_text);
  // A resumed run keeps the original creation time and notes when it resumed.
  h5::write_attr(meta.get(), h5::has_attr(meta.get(), "created") ? "resumed" : "created",
                 iso_time_utc());
  h5::write_attr(meta.get(), "hostname", host_name());
  // the hot loops' vector level (same bits at every level; for the timings)
  h5::write_attr(meta.get(), "simd_level", std::string(simd_name(simd_level())));
  impl_->flush_file();
  });
}

}  // namespace grainlab
