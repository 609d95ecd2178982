#include "json_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cpgwalk::apps {

std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  // 12 significant digits: far below any measurement's noise here, and readable
  // (10.000000000000153 s of accumulated time steps prints as 10).
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

void JsonWriter::newline() {
  out_ += '\n';
  out_.append(2 * stack_.size(), ' ');
}

void JsonWriter::before_value() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!stack_.empty() && stack_.back()) throw std::logic_error("JsonWriter: value in an object without a key");
  if (!stack_.empty()) {
    if (!first_) out_ += ',';
    newline();
  } else if (!out_.empty()) {
    throw std::logic_error("JsonWriter: more than one top-level value");
  }
  first_ = false;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  if (stack_.empty() || !stack_.back() || after_key_) throw std::logic_error("JsonWriter: key outside an object");
  if (!first_) out_ += ',';
  newline();
  first_ = false;
  out_ += json_quote(k);
  out_ += ": ";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  stack_.push_back(true);
  first_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  stack_.push_back(false);
  first_ = true;
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  if (stack_.empty() || !stack_.back() || after_key_) throw std::logic_error("JsonWriter: unbalanced end_object");
  const bool empty = first_;
  stack_.pop_back();
  if (!empty) newline();
  out_ += '}';
  first_ = false;
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (stack_.empty() || stack_.back()) throw std::logic_error("JsonWriter: unbalanced end_array");
  const bool empty = first_;
  stack_.pop_back();
  if (!empty) newline();
  out_ += ']';
  first_ = false;
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  before_value();
  out_ += json_number(v);
  return *this;
}

JsonWriter& JsonWriter::value(long long v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(unsigned long long v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  before_value();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  before_value();
  out_ += json_quote(s);
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::numbers(const std::vector<double>& v) {
  before_value();
  out_ += '[';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out_ += ", ";
    out_ += json_number(v[i]);
  }
  out_ += ']';
  return *this;
}

std::string JsonWriter::str() const {
  if (!stack_.empty() || after_key_ || out_.empty()) throw std::logic_error("JsonWriter: incomplete document");
  return out_ + "\n";
}

}  // namespace cpgwalk::apps
