#include "core/demos/writer.h"

#include <bit>
#include <cstdio>
#include <vector>

#include "core/common/error.h"
#include "core/demos/hdf5_util.h"

namespace apprentice::demos {
namespace {

using internal::Handle;

[[noreturn]] void IoFail(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::kIo, path + ": " + what);
}

// Dataset creation without modification times in the object headers, so the same data always
// gives the same bytes (HDF5 records them by default).
Handle UntimedDatasetCreation() {
  Handle dcpl = internal::PropertyList(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl.get(), false);
  return dcpl;
}

// The checksum of the bytes just written: the memory buffer equals the stored bytes, since the
// file types (IEEE f32 little-endian, int8 enum) match the host's native ones on every target.
void WriteChecksum(hid_t dset, const std::string& path, const char* name, const void* data,
                   size_t bytes) {
  static_assert(std::endian::native == std::endian::little,
                "checksums assume a little-endian host");
  const uint64_t checksum = internal::Fnv1a64(data, bytes);
  Handle space = internal::Space(H5Screate(H5S_SCALAR));
  Handle attr = internal::Attribute(H5Acreate2(dset, internal::kChecksumAttribute, H5T_STD_U64LE,
                                               space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_UINT64, &checksum) < 0) {
    IoFail(path, std::string("cannot write the checksum of dataset '") + name + "'");
  }
}

void WriteFloat(hid_t file, const std::string& path, const char* name, const std::vector<float>& v,
                size_t rows, size_t cols, bool two_d) {
  hsize_t dims[2] = {rows, cols};
  Handle space = internal::Space(H5Screate_simple(two_d ? 2 : 1, dims, nullptr));
  Handle dcpl = UntimedDatasetCreation();
  Handle dset = internal::Dataset(H5Dcreate2(file, name, H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                                             dcpl.get(), H5P_DEFAULT));
  if (!dset.valid() ||
      H5Dwrite(dset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    IoFail(path, std::string("cannot write dataset '") + name + "'");
  }
  WriteChecksum(dset.get(), path, name, v.data(), v.size() * sizeof(float));
}

Handle BoolType() {
  // h5py's representation of numpy bool.
  Handle t = internal::Type(H5Tenum_create(H5T_NATIVE_INT8));
  int8_t value = 0;
  H5Tenum_insert(t.get(), "FALSE", &value);
  value = 1;
  H5Tenum_insert(t.get(), "TRUE", &value);
  return t;
}

void WriteFlags(hid_t file, const std::string& path, const char* name,
                const std::vector<uint8_t>& v) {
  hsize_t dims[1] = {v.size()};
  Handle space = internal::Space(H5Screate_simple(1, dims, nullptr));
  Handle type = BoolType();
  Handle dcpl = UntimedDatasetCreation();
  Handle dset = internal::Dataset(
      H5Dcreate2(file, name, type.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!dset.valid() ||
      H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    IoFail(path, std::string("cannot write dataset '") + name + "'");
  }
  WriteChecksum(dset.get(), path, name, v.data(), v.size());
}

void WriteStringAttribute(hid_t file, const std::string& path, const char* name,
                          const std::string& value) {
  Handle type = internal::Type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space = internal::Space(H5Screate(H5S_SCALAR));
  Handle attr = internal::Attribute(
      H5Acreate2(file, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const char* text = value.c_str();
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), &text) < 0) {
    IoFail(path, std::string("cannot write attribute '") + name + "'");
  }
}

void WriteIntAttribute(hid_t file, const std::string& path, const char* name, int64_t value) {
  Handle space = internal::Space(H5Screate(H5S_SCALAR));
  Handle attr = internal::Attribute(
      H5Acreate2(file, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0) {
    IoFail(path, std::string("cannot write attribute '") + name + "'");
  }
}

void WriteDoublesAttribute(hid_t file, const std::string& path, const char* name,
                           const std::vector<double>& values) {
  hsize_t dims[1] = {values.size()};
  Handle space = internal::Space(values.empty() ? H5Screate(H5S_NULL)
                                                : H5Screate_simple(1, dims, nullptr));
  Handle attr = internal::Attribute(
      H5Acreate2(file, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() ||
      (!values.empty() && H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0)) {
    IoFail(path, std::string("cannot write attribute '") + name + "'");
  }
}

}  // namespace

void WriteDataset(const std::string& path, const DemoDataset& data) {
  Validate(data, path);
  const std::vector<double> returns =
      data.episode_returns.empty() ? data.ComputeEpisodeReturns() : data.episode_returns;
  const std::string tmp = path + ".tmp";
  {
    internal::Hdf5Lock lock;
    // Dense attribute storage (libver 1.8+) lifts the 64 KiB limit on episode_returns.
    Handle fapl = internal::PropertyList(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    Handle fcpl = internal::PropertyList(H5Pcreate(H5P_FILE_CREATE));
    H5Pset_obj_track_times(fcpl.get(), false);  // the root group's header: no times either
    Handle file = internal::File(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
    if (!file.valid()) IoFail(tmp, "cannot create HDF5 file");
    const hid_t f = file.get();
    const size_t n = data.size();
    const size_t od = static_cast<size_t>(data.obs_dim);
    const size_t ad = static_cast<size_t>(data.act_dim);
    WriteFloat(f, tmp, "observations", data.observations, n, od, true);
    WriteFloat(f, tmp, "actions", data.actions, n, ad, true);
    WriteFloat(f, tmp, "rewards", data.rewards, n, 1, false);
    if (!data.dense_rewards.empty()) WriteFloat(f, tmp, "dense_rewards", data.dense_rewards, n, 1, false);
    WriteFlags(f, tmp, "terminals", data.terminals);
    WriteFlags(f, tmp, "timeouts", data.timeouts);
    WriteFloat(f, tmp, "next_observations", data.next_observations, n, od, true);
    WriteStringAttribute(f, tmp, "format", "apprentice-demos/1");
    WriteStringAttribute(f, tmp, "task", data.task);
    WriteStringAttribute(f, tmp, "source", data.source);
    WriteIntAttribute(f, tmp, "obs_dim", data.obs_dim);
    WriteIntAttribute(f, tmp, "act_dim", data.act_dim);
    WriteDoublesAttribute(f, tmp, "episode_returns", returns);
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) IoFail(tmp, "cannot flush");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) IoFail(path, "cannot rename " + tmp);
}

}  // namespace apprentice::demos
