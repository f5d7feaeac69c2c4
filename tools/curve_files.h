// The monitor's log files: CSV (one row per reading, header from RowColumns) and JSONL, and
// reading a CSV back for plotting.
#pragma once

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tools/stats_collector.h"

namespace apprentice::tools {

class RowLog {
 public:
  // Either path may be empty (that log is off). Throws Error(kIo) when a file cannot be opened.
  RowLog(const std::string& csv_path, const std::string& jsonl_path);
  void Append(const MonitorRow& row);

 private:
  std::ofstream csv_, jsonl_;
};

// Columns of a CSV file by name. Throws Error(kDataFile) naming the file and line when it is
// not a numeric CSV with a header.
std::map<std::string, std::vector<double>> ReadCsvColumns(const std::string& path);

}  // namespace apprentice::tools
