// The provenance record of a launch (runs/<name>/provenance.json): what was built (project
// version, git commit and dirty flag, build settings), from which config (the file, the --set
// overrides and the resolved result), by which command, on which host (name, OS, CPU model,
// cores, memory), with which BLAS library and kernel and which library versions, and when.
// apprentice-ctl provenance writes it; scripts/launch_cluster.sh calls that for every launch.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/config.h"

namespace apprentice::runtime {

struct ProvenanceInput {
  std::string config_source;           // the config file as given
  std::vector<std::string> overrides;  // the --set key=value overrides, in order
  Config config;                       // the file with the overrides applied
  std::string command;                 // the command line that launched the run
};

// The record, as a JSON object whose keys keep this order: format, project, start_time (UTC,
// now), command, working_directory, host, blas, libraries, environment, config_source,
// overrides, config_hash (the hash of the run config topic), config. Whatever the host does not
// say (no /proc/cpuinfo, a BLAS that is not OpenBLAS) is "unknown", never an error.
nlohmann::ordered_json MakeProvenance(const ProvenanceInput& input);

// A config as JSON: maps and sequences as they are, scalars typed the way YAML's core schema
// reads them (null, true/false, decimal integers, floats), anything else as a string.
nlohmann::ordered_json ConfigToJson(const Config& config);

// The BLAS library the process uses (the file that provides sgemm_) and, for OpenBLAS, its build
// configuration, kernel (core) and threading model.
nlohmann::ordered_json BlasInfo();

// Writes record to path atomically (indented JSON; bytes that are not UTF-8 are replaced).
// Throws Error(kIo) naming the file.
void WriteProvenance(const std::string& path, const nlohmann::ordered_json& record);

}  // namespace apprentice::runtime
