// Output files that appear whole or not at all: written to a temporary file beside the
// destination and renamed over it on commit(), so a reader (or a crash mid-run) never
// sees half a CSV or JSON file. The temporary file is created exclusively
// (O_CREAT|O_EXCL|O_NOFOLLOW) under an unpredictable name, so a file or symlink planted
// in the folder can never redirect the write.
#pragma once

#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace cpgwalk::apps {

/// A stream buffer writing to a file descriptor; remembers the first failed write.
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd);
  bool failed() const { return failed_; }
  int error() const { return errno_; }

 protected:
  int_type overflow(int_type c) override;
  int sync() override;

 private:
  bool drain();
  int fd_;
  std::vector<char> buf_;
  bool failed_ = false;
  int errno_ = 0;
};

class AtomicFile {
 public:
  /// Creates the temporary file; throws std::runtime_error naming `path` if it cannot.
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  /// Flushes, syncs, closes and renames onto the final path; throws std::runtime_error
  /// naming the file on any write or rename failure.
  void commit();

 private:
  std::string path_, tmp_path_;
  int fd_ = -1;
  FdStreamBuf* buf_ = nullptr;
  std::ostream out_;
  bool committed_ = false;
};

/// True if `a` and `b` name one file: the same device and inode if both exist (links,
/// "..", symlinks), else the same path once their folders are resolved.
bool same_file(const std::string& a, const std::string& b);

/// Writes `text` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace cpgwalk::apps
