// A small CSV writer (RFC 4180 quoting) for benchmark results.
#pragma once

#include <string>
#include <vector>

#include "fabric/common/result.h"

namespace fabric::bench {

// Quotes a field when it holds a comma, a quote or a line break, doubling inner quotes.
std::string CsvEscape(const std::string& field);

// A number as text: %.6g, and "nan" / "inf" / "-inf" for non-finite values (never silently 0).
std::string CsvNumber(double value);

class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> header);
  // Appends one row; a row whose length differs from the header's is padded or cut, so the
  // file stays rectangular (the caller's mistake shows as empty cells, not a broken file).
  void Row(const std::vector<std::string>& fields);
  const std::string& text() const { return text_; }
  Status Save(const std::string& path) const;

 private:
  size_t columns_;
  std::string text_;
};

}  // namespace fabric::bench
