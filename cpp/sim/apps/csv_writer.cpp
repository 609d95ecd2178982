#include "csv_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cpgwalk::apps {
namespace {

std::string quoted_if_needed(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';  // RFC 4180: a quote inside a quoted field is doubled
    out += c;
  }
  return out + "\"";
}

}  // namespace

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> columns)
    : out_(out), columns_(std::move(columns)) {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) out_ << ',';
    out_ << quoted_if_needed(columns_[i]);
  }
  out_ << '\n';
}

void CsvWriter::separator() {
  if (cells_ >= columns_.size()) throw std::logic_error("CsvWriter: more cells than columns");
  if (cells_++) out_ << ',';
}

CsvWriter& CsvWriter::cell(double v) {
  separator();
  if (std::isnan(v)) {
    out_ << "nan";
  } else {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    out_ << buf;
  }
  return *this;
}

CsvWriter& CsvWriter::cell(long long v) {
  separator();
  out_ << v;
  return *this;
}

CsvWriter& CsvWriter::cell(std::string_view text) {
  separator();
  out_ << quoted_if_needed(text);
  return *this;
}

void CsvWriter::end_row() {
  if (cells_ != columns_.size()) {
    throw std::logic_error("CsvWriter: row has " + std::to_string(cells_) + " cells for " +
                           std::to_string(columns_.size()) + " columns");
  }
  out_ << '\n';
  cells_ = 0;
}

}  // namespace cpgwalk::apps
