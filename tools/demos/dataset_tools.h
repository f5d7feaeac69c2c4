// `info` and `merge` of apprentice-demos as library functions (the CLI only prints).
#pragma once

#include <string>
#include <vector>

#include "core/demos/dataset.h"

namespace apprentice::demo_tools {

// A human-readable summary of a dataset: task, source, dims, rows, episodes and, per episode,
// steps, end (terminated / truncated), dense return and sparse (training-reward) return, with
// the mean and range of both.
std::string FormatInfo(const std::string& path, const demos::DemoDataset& data);

struct MergeOptions {
  // Datasets of different tasks (by their task attribute) are refused unless this is set;
  // dimensions must agree either way.
  bool allow_mixed_tasks = false;
};

// Reads every file (ReadDataset; its errors name the file and field) and concatenates them in
// order. The first file sets obs_dim/act_dim; a file whose dims differ is Error(kDataFile)
// "B.h5: obs_dim 9 does not match obs_dim 4 of A.h5". A part that ends inside an episode gets
// timeouts = 1 on its last row so episodes never run across files. episode_returns are kept.
demos::DemoDataset MergeFiles(const std::vector<std::string>& paths, const MergeOptions& options = {});

}  // namespace apprentice::demo_tools
