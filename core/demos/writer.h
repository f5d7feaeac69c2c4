// Writes a DemoDataset as an HDF5 file in the D4RL layout, readable by h5py/D4RL tools:
//   observations (N, obs_dim) f32, actions (N, act_dim) f32, rewards (N) f32,
//   dense_rewards (N) f32 [when present], terminals (N) bool, timeouts (N) bool,
//   next_observations (N, obs_dim) f32;
//   file attributes: format "apprentice-demos/1", task, source, obs_dim, act_dim (int64),
//   episode_returns (f64 array; computed from the rewards when the dataset has none).
// Flags are written as h5py's boolean (an int8 enum FALSE=0/TRUE=1) so numpy reads np.bool_.
#pragma once

#include <string>

#include "core/demos/dataset.h"

namespace apprentice::demos {

// Validates first (Error(kDataFile) naming the field), then writes to "<path>.tmp" and renames,
// so a crash never leaves a half-written file under the final name. Error(kIo) on I/O failure.
// Thread-safe (serialised with every other HDF5 call of this library).
void WriteDataset(const std::string& path, const DemoDataset& data);

}  // namespace apprentice::demos
