#include "core/demos/hdf5_util.h"

namespace apprentice::demos::internal {
namespace {

std::mutex& Hdf5Mutex() {
  // One mutex for the one (non-thread-safe) HDF5 library of the process.
  static std::mutex mutex;
  return mutex;
}

}  // namespace

Hdf5Lock::Hdf5Lock() : lock_(Hdf5Mutex()) {
  H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Hdf5Lock::~Hdf5Lock() { H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_); }

}  // namespace apprentice::demos::internal
