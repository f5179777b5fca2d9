#pragma once
// A results folder is written by one run at a time: an advisory lock on <out>/.grainlab.lock,
// held while the run lives and released by the kernel however it ends (kill -9 included).
// A second run into the same folder is refused as bad input, naming the holder's pid.
#include <string>

namespace grainlab::detail {

class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace grainlab::detail
