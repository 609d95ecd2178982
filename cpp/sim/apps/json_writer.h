// A minimal JSON writer for the run summary (no dependency): objects, arrays, numbers,
// booleans, null and correctly escaped strings. Non-finite numbers become null, since
// JSON has no NaN or Infinity.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cpgwalk::apps {

/// `s` as a JSON string literal, quotes included: escapes ", \, and every control
/// character; bytes >= 0x80 pass through (the input is expected to be UTF-8).
std::string json_quote(std::string_view s);

/// A number as JSON with 12 significant digits, null if non-finite.
std::string json_number(double v);

/// Builds one JSON document with two-space indentation. Call key() before each value
/// inside an object; the writer inserts the commas.
class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(double v);
  JsonWriter& value(long long v);
  JsonWriter& value(int v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(long v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(unsigned long long v);
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& null();
  /// A short array of numbers on one line, e.g. [0.2, 0, 0].
  JsonWriter& numbers(const std::vector<double>& v);
  /// The document, newline-terminated; throws std::logic_error if it is unbalanced.
  std::string str() const;

 private:
  void before_value();
  void newline();
  std::string out_;
  // One entry per open container: true for an object. `first_` tracks commas.
  std::vector<bool> stack_;
  bool first_ = true, after_key_ = false;
};

}  // namespace cpgwalk::apps
