// File helpers. Outputs are written to a temporary name beside the target and renamed into place,
// so an interrupted run never leaves a half-written file under the real name.
#pragma once

#include <string>

namespace cdas {

// Writes `content` to `path` atomically (temporary file + rename). Creates parent directories.
// Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, const std::string& content);

// Reads a whole file; throws InputError naming the path when it cannot be read or is not a
// regular file.
std::string read_file(const std::string& path);

// Throws InputError "<what> '<path>': ..." unless `path` is a regular file (after symlinks): a
// FIFO, socket or device would block or never end when read, and a folder is not a file. Called
// before an input is opened.
void require_regular_file(const std::string& path, const std::string& what);

// A temporary path next to `path` ("<path>.tmp.<pid>") for writers that need a file name
// (HDF5, torch::save); call commit() to rename it into place. The destructor removes an
// uncommitted temporary file.
class AtomicPath {
 public:
  explicit AtomicPath(std::string path);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  const std::string& tmp() const { return tmp_; }
  const std::string& target() const { return target_; }
  void commit();

 private:
  std::string target_;
  std::string tmp_;
  bool committed_ = false;
};

// Removes what a killed run of this process family left beside `path`: "<path>.tmp.<pid>" and
// "<path>.old.<pid>" files or folders whose process no longer runs. A stale ".old" is the
// previous version that a swap moved aside; when `path` itself is missing it is put back instead.
// Returns the number of entries removed or restored.
int clean_stale_siblings(const std::string& path);

// Removes the entries of `folder` named "<prefix><pid>" whose process no longer runs (scratch
// folders of killed runs). Returns how many were removed.
int remove_stale_scratch(const std::string& folder, const std::string& prefix);

// Creates a directory and its parents; throws naming the path on failure.
void make_dirs(const std::string& path);

}  // namespace cdas
