#include "atomic_file.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <random>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace cpgwalk::apps {

FdStreamBuf::FdStreamBuf(int fd) : fd_(fd), buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }

bool FdStreamBuf::drain() {
  const char* p = pbase();
  std::size_t left = static_cast<std::size_t>(pptr() - pbase());
  while (left > 0 && !failed_) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      errno_ = errno;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  setp(buf_.data(), buf_.data() + buf_.size());
  return !failed_;
}

FdStreamBuf::int_type FdStreamBuf::overflow(int_type c) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

int FdStreamBuf::sync() { return drain() ? 0 : -1; }

namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string name_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), out_(nullptr) {
  // The rename at commit() would fail on a directory, after the whole run: refuse it now.
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw std::runtime_error("cannot write '" + path_ + "': it is a directory (give a file name)");
  }
  // An unpredictable name, created exclusively: never a file or link already there.
  std::random_device rd;
  static const char kHex[] = "0123456789abcdef";
  int err = 0;
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    std::string tag;
    for (int i = 0; i < 4; ++i) {
      const unsigned r = rd();
      for (int k = 0; k < 4; ++k) tag += kHex[(r >> (4 * k)) & 15u];
    }
    tmp_path_ = folder_of(path_) + "." + name_of(path_) + "." + tag + ".tmp";
    // 0666 less the umask, as for any file the user's programs create.
    fd_ = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    err = errno;
    if (fd_ < 0 && err != EEXIST) break;
  }
  if (fd_ < 0) {
    throw std::runtime_error("cannot write '" + path_ + "' (" + std::strerror(err) + ")");
  }
  buf_ = new FdStreamBuf(fd_);
  out_.rdbuf(buf_);
}

AtomicFile::~AtomicFile() {
  out_.rdbuf(nullptr);
  delete buf_;
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_path_.c_str());
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_) && !buf_->failed();
  const int err = buf_->failed() ? buf_->error() : 0;
  if (!ok) {
    throw std::runtime_error("writing '" + path_ + "' failed (" + (err ? std::strerror(err) : "disk full?") + ")");
  }
  const int synced = ::fsync(fd_) == 0 ? 0 : errno;
  const int closed = ::close(fd_) == 0 ? 0 : errno;
  fd_ = -1;
  if (synced != 0 || closed != 0) {
    const int e = synced != 0 ? synced : closed;
    throw std::runtime_error("writing '" + path_ + "' failed (" + std::strerror(e) + ")");
  }
  fd_ = -1;
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("cannot rename '" + tmp_path_ + "' to '" + path_ + "' (" +
                             std::strerror(errno) + ")");
  }
  committed_ = true;
}

namespace {

std::string resolved(const std::string& path) {
  std::string folder = folder_of(path);
  if (folder.empty()) folder = ".";
  char buf[PATH_MAX];
  if (::realpath(folder.c_str(), buf) == nullptr) return path;
  return std::string(buf) + "/" + name_of(path);
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  return resolved(a) == resolved(b);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace cpgwalk::apps
