// Command schedules for cpgwalk-gait: a plain-text file of timed body-velocity commands.
//
// Format, one command per line:
//   <t_start_s> <vx_mps> <vy_mps> <vtheta_rad_s>
// fields separated by spaces or tabs; '#' starts a comment (to the end of the line);
// blank lines are ignored. t_start is simulation time (s), >= 0 and strictly increasing.
// Each command holds from its t_start until the next one; before the first one the
// command is zero. Example:
//   # walk forward, then turn left on the spot
//   0    0.2  0  0
//   10   0    0  0.3
#pragma once

#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "cpgwalk/engine/velocity_command.h"

namespace cpgwalk::apps {

struct ScheduleEntry {
  double t_start_s = 0.0;
  engine::BodyVelocity velocity;
  int line = 0;  // where it came from, for messages
};

/// Checks one command; returns an empty string if it is acceptable, else why not.
using VelocityCheck = std::function<std::string(const engine::BodyVelocity&)>;

/// Parses a schedule. Throws UsageError "<name>:<line>: <what>" on a wrong column count,
/// a non-numeric or non-finite value, a negative or non-increasing time, a command that
/// `check` rejects, or a schedule without any command.
std::vector<ScheduleEntry> parse_schedule(std::istream& in, const std::string& name,
                                          const VelocityCheck& check);

/// Reads and parses the file at `path`; an unreadable file is a UsageError too.
std::vector<ScheduleEntry> load_schedule(const std::string& path, const VelocityCheck& check);

/// Index of the entry in force at `t_s`, or -1 before the first entry.
int schedule_index_at(const std::vector<ScheduleEntry>& schedule, double t_s);

}  // namespace cpgwalk::apps
