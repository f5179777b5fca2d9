// A full disk, a quota or a file size limit while results.h5 is written. HDF5 cannot undo a
// write it could make only in part: a flush cut short leaves metadata that points at data
// never written, and the file no longer opens. So before each write the space it needs is
// allocated past the file's end (posix_fallocate, which reports ENOSPC, EDQUOT or EFBIG
// without writing anything): the failure shows there, while the file on disk is still the
// consistent one of the last flush, and the run stops with that file whole. Chosen over
// SWMR (which needs the 1.10 file format whose "open" flag locks a killed run's file) and
// over a write-ahead copy of the file (twice the disk, the cost of a copy at every flush).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sys/stat.h>

#include "grainlab/errors.hpp"
#include "hdf5_impl.hpp"

namespace grainlab {
namespace {

constexpr std::uint64_t kMetadataSlack = 256 * 1024;  // object headers, B-tree nodes, heaps

int file_descriptor(hid_t file) {
  int* fd = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, reinterpret_cast<void**>(&fd)) < 0 || !fd) return -1;
  return *fd;
}

}  // namespace

std::uint64_t Hdf5Recorder::Impl::pending_bytes() const {
  std::uint64_t b = 0;
  for (const auto& [name, s] : series) {
    const std::uint64_t rows = s.pending_rows();
    if (rows == 0) continue;
    const std::uint64_t chunks = rows / kSeriesChunkRows + 2;  // a block may straddle two chunks
    b += s.columns.size() * (chunks * kSeriesChunkRows * sizeof(double) + 4096);
  }
  return b;
}

void Hdf5Recorder::Impl::reserve(std::uint64_t bytes, const std::string& what) {
  if (failed)
    throw OutputError(file_path + ": not written (" + what + ") after an earlier failed write");
  // Tests only: no reservation, as on a file system without fallocate, so that a failure
  // reaches HDF5 and the fallback below (FullDisk.WithoutTheReservationHdf5sFailedWriteKeepsTheLastFlush).
  static const bool unreserved = std::getenv("GRAINLAB_TEST_NO_RESERVATION") != nullptr;
  if (unreserved) return;
  const int fd = file_descriptor(file.get());
  haddr_t eoa = 0;
  if (fd < 0 || H5Fget_eoa(file.get(), &eoa) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return;  // not a POSIX file driver: HDF5's own errors are all there is
  }
  const std::uint64_t want = 2 * bytes + kMetadataSlack;
  const int err = posix_fallocate(fd, static_cast<off_t>(eoa), static_cast<off_t>(want));
  if (err == 0 || err == EINVAL || err == EOPNOTSUPP) return;  // no fallocate there: unchecked
  failed = true;  // nothing of this write reached the file: it closes as of its last flush
  throw OutputError(file_path + ": no room to write " + what + " (" + std::to_string(want / 1024) +
                    " KiB past its " + std::to_string(eoa / 1024) + " KiB): " + std::strerror(err) +
                    "; the file holds everything up to its last flush. Free space (or raise the quota "
                    "or the file size limit) and resume from the last checkpoint");
}

void Hdf5Recorder::Impl::trim() {
  const int fd = file_descriptor(file.get());
  haddr_t eoa = 0;
  struct stat st {};
  if (fd < 0 || H5Fget_eoa(file.get(), &eoa) < 0 || fstat(fd, &st) != 0) {
    H5Eclear2(H5E_DEFAULT);
    return;
  }
  if (static_cast<haddr_t>(st.st_size) > eoa && ftruncate(fd, static_cast<off_t>(eoa)) != 0) {
    // the reserve stays allocated: harmless (HDF5 reads to its end of allocation only)
  }
}

void Hdf5Recorder::Impl::write_failed(const std::string& what, const std::string& cause) {
  failed = true;
  // HDF5 holds dirty metadata of the write that failed; flushed at close or at exit it would
  // overwrite the last consistent state with a half one. Its descriptor now reads /dev/null:
  // every later write of HDF5's fails harmlessly, the file on disk stays as it was.
  const int fd = file_descriptor(file.get());
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fd >= 0 && null_fd >= 0) ::dup2(null_fd, fd);
  if (null_fd >= 0) ::close(null_fd);
  H5Eclear2(H5E_DEFAULT);
  throw OutputError(file_path + ": writing " + what + " failed: " + cause +
                    "; the file holds everything up to its last flush. Free space (or raise the quota or "
                    "the file size limit) and resume from the last checkpoint");
}

}  // namespace grainlab
