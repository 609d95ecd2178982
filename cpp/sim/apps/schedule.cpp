#include "schedule.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "gait_options.h"

namespace cpgwalk::apps {
namespace {

constexpr int kColumns = 4;
const char* const kColumnNames[kColumns] = {"t_start_s", "vx", "vy", "vtheta"};

bool to_double(const std::string& text, double* out) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(begin, &end);
  return end != begin && *end == '\0' && errno != ERANGE && std::isfinite(*out);
}

}  // namespace

std::vector<ScheduleEntry> parse_schedule(std::istream& in, const std::string& name,
                                          const VelocityCheck& check) {
  std::vector<ScheduleEntry> out;
  std::string raw;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw UsageError(name + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, raw)) {
    ++line_no;
    const std::size_t hash = raw.find('#');
    std::istringstream fields(raw.substr(0, hash));
    std::vector<std::string> cols;
    for (std::string f; fields >> f;) cols.push_back(f);
    if (cols.empty()) continue;
    if (cols.size() != kColumns) {
      fail("expected 4 columns '<t_start_s> <vx> <vy> <vtheta>', got " + std::to_string(cols.size()));
    }
    double v[kColumns];
    for (int c = 0; c < kColumns; ++c) {
      if (!to_double(cols[c], &v[c])) {
        fail(std::string(kColumnNames[c]) + ": expected a finite number, got '" + cols[c] + "'");
      }
    }
    ScheduleEntry e;
    e.t_start_s = v[0];
    e.velocity = {v[1], v[2], v[3]};
    e.line = line_no;
    if (e.t_start_s < 0) fail("t_start_s must be >= 0, got " + cols[0]);
    if (!out.empty() && !(e.t_start_s > out.back().t_start_s)) {
      fail("t_start_s must increase strictly: " + cols[0] + " after " +
           std::to_string(out.back().t_start_s) + " (line " + std::to_string(out.back().line) + ")");
    }
    if (const std::string bad = check(e.velocity); !bad.empty()) fail(bad);
    out.push_back(e);
  }
  if (in.bad()) fail("read error");
  if (out.empty()) {
    throw UsageError(name + ": no command in the schedule (expected lines '<t_start_s> <vx> <vy> <vtheta>')");
  }
  return out;
}

std::vector<ScheduleEntry> load_schedule(const std::string& path, const VelocityCheck& check) {
  // A directory opens fine as an ifstream on Linux and then reads nothing: reject it here.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    throw UsageError(path + ": cannot read the schedule file (not a regular file)");
  }
  std::ifstream in(path);
  if (!in) {
    throw UsageError(path + ": cannot read the schedule file (" + std::string(std::strerror(errno)) + ")");
  }
  return parse_schedule(in, path, check);
}

int schedule_index_at(const std::vector<ScheduleEntry>& schedule, double t_s) {
  int index = -1;
  for (std::size_t i = 0; i < schedule.size() && schedule[i].t_start_s <= t_s; ++i) index = static_cast<int>(i);
  return index;
}

}  // namespace cpgwalk::apps
