// Reads a demonstration file in the D4RL layout (see writer.h): files this project writes, and
// D4RL-style files a user brings (h5py output: bool flags, float32 or float64 arrays, extra groups
// such as infos/ or metadata/ are ignored). Every error is Error(kDataFile) and names the file
// and the field: "demos/x.h5: field 'actions': expected 2 dimensions (N, act_dim), got 3".
#pragma once

#include <string>

#include "core/demos/dataset.h"

namespace apprentice::demos {

struct ReadOptions {
  // Dimensions the task needs; 0 accepts whatever the file has. A file whose shapes differ is
  // rejected (field 'observations' / 'actions') and the message names task_name.
  int expected_obs_dim = 0;
  int expected_act_dim = 0;
  std::string task_name;
};

// Accepted dtypes: observations/actions/rewards/dense_rewards/next_observations float32 or
// float64 (converted to float32; a float64 value outside float range is reported as non-finite);
// terminals/timeouts bool (h5py enum), or any integer type holding only 0 and 1.
// 1-D fields may also be (N, 1); actions may be (N) when act_dim is 1.
// next_observations may be missing (older D4RL files): it is then derived from the following row
// inside each episode, and a row that ends in a timeout (or ends the file) without a successor is
// dropped, its predecessor becoming the truncated end of the episode.
// Attributes obs_dim/act_dim, when present, must agree with the shapes. Validated with Validate().
// Thread-safe (serialised with every other HDF5 call of this library). Cost O(file size).
DemoDataset ReadDataset(const std::string& path, const ReadOptions& options = {});

}  // namespace apprentice::demos
