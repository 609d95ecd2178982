// Comma-separated rows with a fixed header. Numbers are written with 9 significant
// digits (enough for sub-micrometre positions at tens of metres); NaN is written "nan",
// which numpy and pandas read back as NaN. Text cells are quoted only if they need it.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace cpgwalk::apps {

class CsvWriter {
 public:
  /// Writes the header row at once.
  CsvWriter(std::ostream& out, std::vector<std::string> columns);
  const std::vector<std::string>& columns() const { return columns_; }

  CsvWriter& cell(double v);
  CsvWriter& cell(long long v);
  CsvWriter& cell(std::string_view text);
  /// Ends the row; throws std::logic_error if it does not have one cell per column.
  void end_row();

 private:
  void separator();
  std::ostream& out_;
  std::vector<std::string> columns_;
  std::size_t cells_ = 0;
};

}  // namespace cpgwalk::apps
