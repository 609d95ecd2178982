// What the robot-file tests share: a robot file's text from robots/, the same text with one
// edit, and the message a bad file fails with. One definition, so that every test edits a
// file the same way (the edit must find its text, or the test fails naming it).
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cpgwalk/sim/model/robot_file.h"

namespace cpgwalk::test {

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

/// The path of robots/<name>.toml in the source tree.
inline std::string robot_file_path(const std::string& name) {
  return std::string(CPGWALK_ROBOTS_DIR) + "/" + name + ".toml";
}

/// The text of robots/<name>.toml.
inline std::string robot_file_text(const std::string& name) {
  std::ifstream in(robot_file_path(name));
  EXPECT_TRUE(in.good()) << robot_file_path(name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text` with the first `from` replaced by `to`; a `from` that does not occur fails the
/// test (an edit that silently changes nothing would test the unedited file).
inline std::string edited_text(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// robots/<name>.toml with one edit, parsed as `source` with the URDF resolved against
/// robots/ (as the file itself would be).
inline sim::RobotSpec edited_robot(const std::string& name, const std::string& from, const std::string& to,
                                   const std::string& source) {
  return sim::parse_robot_file(edited_text(robot_file_text(name), from, to), source, CPGWALK_ROBOTS_DIR);
}

/// The message of parsing `text` as `source`, which must fail.
inline std::string robot_file_error(const std::string& text, const std::string& source) {
  try {
    sim::parse_robot_file(text, source, CPGWALK_ROBOTS_DIR);
  } catch (const sim::RobotFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << source << " parsed";
  return "";
}

}  // namespace cpgwalk::test
