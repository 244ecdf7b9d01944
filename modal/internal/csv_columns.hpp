#pragma once
// The numeric rows below the header of a CSV file, as the record, channel and FRF readers of
// modal/ read them (implementation only): blank lines are skipped, every other line has one
// finite number per column.
#include <istream>
#include <string>
#include <vector>

#include "modal/error.hpp"

namespace redmill {

struct CsvColumns {
  std::vector<std::vector<double>> values;  // per column, one value per row
  std::vector<int> lines;                   // the line number of each row
};

// How a reader words the errors of a row.
struct CsvRowWording {
  std::string wrong_count;  // after "line N: K" of a row of K fields, e.g. " columns, expected 4"
  // "'x' is not a number" and "value x is not finite" instead of "'x' is not a finite number".
  bool not_finite_apart = false;
};

// The rows of `in` to its end, one field per name of `columns`; `line_number` is that of the
// line read last (the header) and advances with the rows. Errors name `file`, the line and the
// column.
Expected<CsvColumns> read_csv_columns(std::istream& in, int& line_number, const std::string& file,
                                      const std::vector<std::string>& columns,
                                      const CsvRowWording& wording);

}  // namespace redmill
