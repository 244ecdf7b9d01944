#include "modal/internal/csv_columns.hpp"

#include <cmath>

#include "modal/internal/text_fields.hpp"

namespace redmill {

Expected<CsvColumns> read_csv_columns(std::istream& in, int& line_number, const std::string& file,
                                      const std::vector<std::string>& columns,
                                      const CsvRowWording& wording) {
  CsvColumns result;
  result.values.resize(columns.size());
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const std::string row = text::trim(line);
    if (row.empty()) continue;
    const auto fields = text::split(row);
    const std::string where = file + ": line " + std::to_string(line_number);
    if (fields.size() != columns.size()) {
      return fail(where + ": " + std::to_string(fields.size()) + wording.wrong_count);
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string at = where + ", column " + columns[c] + ": ";
      double v = 0.0;
      const bool is_number = text::parse_double(fields[c], v);
      if (wording.not_finite_apart && !is_number) {
        return fail(at + "'" + fields[c] + "' is not a number");
      }
      if (wording.not_finite_apart && !std::isfinite(v)) {
        return fail(at + "value " + fields[c] + " is not finite");
      }
      if (!is_number || !std::isfinite(v)) {
        return fail(at + "'" + fields[c] + "' is not a finite number");
      }
      result.values[c].push_back(v);
    }
    result.lines.push_back(line_number);
  }
  return result;
}

}  // namespace redmill
