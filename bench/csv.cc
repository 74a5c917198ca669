#include "csv.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace fabric::bench {

std::string CsvEscape(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string CsvNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

CsvWriter::CsvWriter(std::vector<std::string> header) : columns_(header.size()) { Row(header); }

void CsvWriter::Row(const std::vector<std::string>& fields) {
  for (size_t i = 0; i < columns_; ++i) {
    if (i > 0) text_ += ',';
    if (i < fields.size()) text_ += CsvEscape(fields[i]);
  }
  text_ += '\n';
}

Status CsvWriter::Save(const std::string& path) const {
  std::ofstream file(path, std::ios::binary);
  if (!file) return Error{"cannot write " + path};
  file << text_;
  if (!file) return Error{"write failed: " + path};
  return Status::Ok();
}

}  // namespace fabric::bench
