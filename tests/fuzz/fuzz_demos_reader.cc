// The HDF5 demonstration reader (core/demos/reader.h ReadDataset): the input is written to a file
// and read, with and without expected dimensions. HDF5's own error stack printing is off (every
// failure must surface as an apprentice::Error from the reader anyway).
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/demos/reader.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = (apprentice::fuzz::ScratchDir() / "demos.h5").string();
  apprentice::fuzz::WriteFile(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)apprentice::demos::ReadDataset(path);
  } catch (const apprentice::Error&) {
  }
  try {
    apprentice::demos::ReadOptions options;
    options.expected_obs_dim = 3;
    options.expected_act_dim = 2;
    options.task_name = "fuzz";
    (void)apprentice::demos::ReadDataset(path, options);
  } catch (const apprentice::Error&) {
  }
  return 0;
}
