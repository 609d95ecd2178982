// Output files that appear whole or not at all: written to "<path>.tmp.<pid>" and
// renamed over <path> on commit(), so a reader (or a crash mid-run) never sees half a
// CSV or JSON file.
#pragma once

#include <fstream>
#include <string>

namespace cpgwalk::apps {

class AtomicFile {
 public:
  /// Opens the temporary file; throws std::runtime_error naming `path` if it cannot.
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  /// Flushes, closes and renames onto the final path; throws std::runtime_error on any
  /// write or rename failure.
  void commit();

 private:
  std::string path_, tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace cpgwalk::apps
