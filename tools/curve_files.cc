#include "tools/curve_files.h"

#include <iomanip>
#include <sstream>

#include "core/common/error.h"

namespace apprentice::tools {

RowLog::RowLog(const std::string& csv_path, const std::string& jsonl_path) {
  if (!csv_path.empty()) {
    csv_.open(csv_path);
    if (!csv_) throw Error(ErrorCode::kIo, csv_path + ": cannot open for writing");
    csv_ << std::setprecision(12);  // counts stay exact (env steps reach millions)
    const auto cols = RowColumns();
    for (size_t i = 0; i < cols.size(); ++i) csv_ << (i ? "," : "") << cols[i];
    csv_ << "\n" << std::flush;
  }
  if (!jsonl_path.empty()) {
    jsonl_.open(jsonl_path);
    if (!jsonl_) throw Error(ErrorCode::kIo, jsonl_path + ": cannot open for writing");
    jsonl_ << std::setprecision(12);
  }
}

void RowLog::Append(const MonitorRow& row) {
  const auto cols = RowColumns();
  const auto values = RowValues(row);
  if (csv_.is_open()) {
    for (size_t i = 0; i < values.size(); ++i) csv_ << (i ? "," : "") << values[i];
    csv_ << "\n" << std::flush;
  }
  if (jsonl_.is_open()) {
    jsonl_ << "{";
    for (size_t i = 0; i < values.size(); ++i)
      jsonl_ << (i ? ", " : "") << '"' << cols[i] << "\": " << values[i];
    jsonl_ << "}\n" << std::flush;
  }
}

std::map<std::string, std::vector<double>> ReadCsvColumns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kDataFile, path + ": cannot open");
  std::string line;
  if (!std::getline(in, line))
    throw Error(ErrorCode::kDataFile, path + ": empty file, expected a header");
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string name;
    while (std::getline(ss, name, ',')) names.push_back(name);
  }
  std::map<std::string, std::vector<double>> columns;
  for (const auto& n : names) columns[n];
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    size_t i = 0;
    while (std::getline(ss, cell, ',')) {
      if (i >= names.size())
        throw Error(ErrorCode::kDataFile,
                    path + ": line " + std::to_string(line_no) + ": more cells than columns");
      try {
        columns[names[i]].push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw Error(ErrorCode::kDataFile, path + ": line " + std::to_string(line_no) +
                                              ", column '" + names[i] + "': not a number: '" +
                                              cell + "'");
      }
      ++i;
    }
    if (i != names.size())
      throw Error(ErrorCode::kDataFile, path + ": line " + std::to_string(line_no) + ": " +
                                            std::to_string(i) + " cells, expected " +
                                            std::to_string(names.size()));
  }
  return columns;
}

}  // namespace apprentice::tools
