#include "core/demos/reader.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "core/common/error.h"
#include "core/demos/hdf5_util.h"

namespace apprentice::demos {
namespace {

using internal::Handle;

class FieldReader {
 public:
  FieldReader(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw Error(ErrorCode::kDataFile, path_ + ": field '" + field + "': " + what);
  }

  bool Exists(const char* name) const { return H5Lexists(file_, name, H5P_DEFAULT) > 0; }

  // Opens a dataset and returns its dims (rank ≤ 2).
  Handle Open(const std::string& name, std::vector<hsize_t>* dims) const {
    if (!Exists(name.c_str())) Fail(name, "missing");
    Handle dset = internal::Dataset(H5Dopen2(file_, name.c_str(), H5P_DEFAULT));
    if (!dset.valid()) Fail(name, "is not a dataset");
    Handle space = internal::Space(H5Dget_space(dset.get()));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0 || rank > 2) Fail(name, "has rank " + std::to_string(rank) + ", expected 1 or 2");
    dims->assign(static_cast<size_t>(rank), 0);
    H5Sget_simple_extent_dims(space.get(), dims->data(), nullptr);
    return dset;
  }

  // Checks the dataset's checksum attribute (see hdf5_util.h) against its stored bytes; a
  // dataset without one is remembered in unchecked().
  void VerifyChecksum(const std::string& name, hid_t dset) {
    if (H5Aexists(dset, internal::kChecksumAttribute) <= 0) {
      unchecked_.push_back(name);
      return;
    }
    Handle attr = internal::Attribute(H5Aopen(dset, internal::kChecksumAttribute, H5P_DEFAULT));
    uint64_t stored = 0;
    if (!attr.valid() || H5Aread(attr.get(), H5T_NATIVE_UINT64, &stored) < 0) {
      Fail(name, std::string("attribute '") + internal::kChecksumAttribute + "' cannot be read");
    }
    // Read with the file's own type: no conversion, so the buffer holds the stored bytes.
    Handle type = internal::Type(H5Dget_type(dset));
    Handle space = internal::Space(H5Dget_space(dset));
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    std::vector<unsigned char> raw(static_cast<size_t>(points > 0 ? points : 0) *
                                   H5Tget_size(type.get()));
    if (!raw.empty() && H5Dread(dset, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
      Fail(name, "cannot be read");
    }
    const uint64_t actual = internal::Fnv1a64(raw.data(), raw.size());
    if (actual != stored) {
      char what[160];
      std::snprintf(what, sizeof what,
                    "checksum mismatch (%s: stored %016llx, data gives %016llx): the data is "
                    "damaged",
                    internal::kChecksumAttribute, static_cast<unsigned long long>(stored),
                    static_cast<unsigned long long>(actual));
      Fail(name, what);
    }
  }

  const std::vector<std::string>& unchecked() const { return unchecked_; }

  static std::string Shape(const std::vector<hsize_t>& dims) {
    std::string s = "(";
    for (size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
    return s + ")";
  }

  // Reads an (rows, cols) float field; cols == 0 means "take the file's width".
  std::vector<float> ReadFloats(const std::string& name, size_t rows, size_t* cols, bool allow_1d) {
    std::vector<hsize_t> dims;
    Handle dset = Open(name, &dims);
    VerifyChecksum(name, dset.get());
    Handle type = internal::Type(H5Dget_type(dset.get()));
    if (H5Tget_class(type.get()) != H5T_FLOAT) {
      Fail(name, "has dtype " + DtypeName(type.get()) + ", expected float32 or float64");
    }
    const size_t size = H5Tget_size(type.get());
    if (size != 4 && size != 8)
      Fail(name,
           "has a " + std::to_string(size * 8) + "-bit float dtype, expected float32 or float64");
    size_t width = 1;
    if (dims.size() == 2) {
      width = dims[1];
    } else if (!allow_1d) {
      Fail(name, "has shape " + Shape(dims) + ", expected 2 dimensions (N, dim)");
    }
    if (dims.empty() || dims[0] != rows) {
      Fail(name, "has shape " + Shape(dims) + ", expected " + std::to_string(rows) + " rows");
    }
    if (*cols != 0 && width != *cols) {
      Fail(name, "has shape " + Shape(dims) + ", expected " + std::to_string(*cols) + " columns");
    }
    *cols = width;
    std::vector<float> out;
    if (size == 8) {
      // Read as double and convert here, so out-of-range values show as non-finite.
      std::vector<double> d(rows * width);
      if (H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data()) < 0) {
        Fail(name, "cannot be read");
      }
      out.resize(d.size());
      for (size_t i = 0; i < d.size(); ++i) {
        out[i] = std::abs(d[i]) > std::numeric_limits<float>::max()
                     ? std::numeric_limits<float>::infinity()
                     : static_cast<float>(d[i]);
      }
    } else {
      out.resize(rows * width);
      if (H5Dread(dset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
        Fail(name, "cannot be read");
      }
    }
    return out;
  }

  std::vector<uint8_t> ReadFlags(const std::string& name, size_t rows) {
    std::vector<hsize_t> dims;
    Handle dset = Open(name, &dims);
    VerifyChecksum(name, dset.get());
    if (dims.empty() || dims[0] != rows || (dims.size() == 2 && dims[1] != 1)) {
      Fail(name, "has shape " + Shape(dims) + ", expected (" + std::to_string(rows) + ")");
    }
    Handle type = internal::Type(H5Dget_type(dset.get()));
    const H5T_class_t cls = H5Tget_class(type.get());
    std::vector<uint8_t> out(rows);
    if (cls == H5T_ENUM) {
      // h5py bool: an enum over a 1-byte integer. Read the raw base values.
      if (H5Tget_size(type.get()) != 1) Fail(name, "is an enum wider than one byte, expected bool");
      Handle native = internal::Type(H5Tget_native_type(type.get(), H5T_DIR_ASCEND));
      if (H5Dread(dset.get(), native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
        Fail(name, "cannot be read");
      }
      for (size_t i = 0; i < rows; ++i) CheckFlag(name, i, static_cast<int8_t>(out[i]));
    } else if (cls == H5T_INTEGER) {
      std::vector<int64_t> v(rows);
      if (H5Dread(dset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
        Fail(name, "cannot be read");
      }
      for (size_t i = 0; i < rows; ++i) {
        CheckFlag(name, i, v[i]);
        out[i] = static_cast<uint8_t>(v[i]);
      }
    } else {
      Fail(name, "has dtype " + DtypeName(type.get()) + ", expected bool or uint8");
    }
    return out;
  }

  void CheckFlag(const std::string& name, size_t row, int64_t value) const {
    if (value != 0 && value != 1) {
      Fail(name, "value " + std::to_string(value) + " at row " + std::to_string(row) +
                     " is not a flag (0 or 1)");
    }
  }

  static std::string DtypeName(hid_t type) {
    const size_t bits = H5Tget_size(type) * 8;
    switch (H5Tget_class(type)) {
      case H5T_FLOAT:
        return "float" + std::to_string(bits);
      case H5T_INTEGER:
        return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
      case H5T_STRING:
        return "string";
      case H5T_ENUM:
        return "enum";
      case H5T_COMPOUND:
        return "compound";
      default:
        return "an unsupported type";
    }
  }

  std::optional<std::string> StringAttribute(const char* name) const {
    if (H5Aexists(file_, name) <= 0) return std::nullopt;
    Handle attr = internal::Attribute(H5Aopen(file_, name, H5P_DEFAULT));
    Handle type = internal::Type(H5Aget_type(attr.get()));
    if (H5Tget_class(type.get()) != H5T_STRING) Fail(name, "attribute is not a string");
    // H5Aread writes one string per element: an array attribute would overrun the one string
    // read here.
    {
      Handle space = internal::Space(H5Aget_space(attr.get()));
      if (H5Sget_simple_extent_npoints(space.get()) != 1) Fail(name, "attribute is not one string");
    }
    if (H5Tis_variable_str(type.get()) > 0) {
      char* text = nullptr;
      Handle mem = internal::Type(H5Tcopy(H5T_C_S1));
      H5Tset_size(mem.get(), H5T_VARIABLE);
      H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
      if (H5Aread(attr.get(), mem.get(), &text) < 0) Fail(name, "attribute cannot be read");
      std::string s = text ? text : "";
      Handle space = internal::Space(H5Aget_space(attr.get()));
      H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &text);
      return s;
    }
    const size_t size = H5Tget_size(type.get());
    std::string s(size, '\0');
    if (H5Aread(attr.get(), type.get(), s.data()) < 0) Fail(name, "attribute cannot be read");
    s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
    return s;
  }

  std::optional<int64_t> IntAttribute(const char* name) const {
    if (H5Aexists(file_, name) <= 0) return std::nullopt;
    Handle attr = internal::Attribute(H5Aopen(file_, name, H5P_DEFAULT));
    Handle type = internal::Type(H5Aget_type(attr.get()));
    Handle space = internal::Space(H5Aget_space(attr.get()));
    if (H5Tget_class(type.get()) != H5T_INTEGER || H5Sget_simple_extent_npoints(space.get()) != 1) {
      Fail(name, "attribute is not an integer");
    }
    int64_t v = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0) Fail(name, "attribute cannot be read");
    return v;
  }

  std::vector<double> DoublesAttribute(const char* name) const {
    if (H5Aexists(file_, name) <= 0) return {};
    Handle attr = internal::Attribute(H5Aopen(file_, name, H5P_DEFAULT));
    Handle type = internal::Type(H5Aget_type(attr.get()));
    Handle space = internal::Space(H5Aget_space(attr.get()));
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) Fail(name, "attribute is not numeric");
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    std::vector<double> v(n > 0 ? static_cast<size_t>(n) : 0);
    if (!v.empty() && H5Aread(attr.get(), H5T_NATIVE_DOUBLE, v.data()) < 0) {
      Fail(name, "attribute cannot be read");
    }
    return v;
  }

 private:
  hid_t file_;
  std::string path_;
  std::vector<std::string> unchecked_;
};

// Older D4RL files have no next_observations: derive them (see reader.h).
void DeriveNextObservations(DemoDataset* d) {
  const size_t od = static_cast<size_t>(d->obs_dim);
  const size_t ad = static_cast<size_t>(d->act_dim);
  DemoDataset out;
  out.task = d->task;
  out.source = d->source;
  out.obs_dim = d->obs_dim;
  out.act_dim = d->act_dim;
  const bool dense = !d->dense_rewards.empty();
  for (const Episode& e : d->Episodes()) {
    for (size_t row = e.begin; row < e.end; ++row) {
      const bool last = row + 1 == e.end;
      if (last && !e.terminated) {
        // No successor row: the step cannot be kept; its predecessor now ends the episode.
        if (row > e.begin) out.timeouts.back() = 1;
        continue;
      }
      out.observations.insert(out.observations.end(), d->observation(row),
                              d->observation(row) + od);
      out.actions.insert(out.actions.end(), d->action(row), d->action(row) + ad);
      out.rewards.push_back(d->rewards[row]);
      if (dense) out.dense_rewards.push_back(d->dense_rewards[row]);
      out.terminals.push_back(d->terminals[row]);
      out.timeouts.push_back(0);
      // A terminal step's next observation is never bootstrapped from; repeat the observation.
      const float* next = last ? d->observation(row) : d->observation(row + 1);
      out.next_observations.insert(out.next_observations.end(), next, next + od);
    }
  }
  *d = std::move(out);
}

}  // namespace

DemoDataset ReadDataset(const std::string& path, const ReadOptions& options) {
  DemoDataset d;
  bool derive_next = false;
  {
    internal::Hdf5Lock lock;
    if (H5Fis_hdf5(path.c_str()) <= 0) {
      throw Error(ErrorCode::kDataFile, path + ": not an HDF5 file (or cannot be opened)");
    }
    Handle file = internal::File(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file.valid()) throw Error(ErrorCode::kDataFile, path + ": cannot open as HDF5");
    FieldReader r(file.get(), path);

    std::vector<hsize_t> obs_dims;
    r.Open("observations", &obs_dims);
    if (obs_dims.size() != 2) {
      r.Fail("observations",
             "has shape " + FieldReader::Shape(obs_dims) + ", expected 2 dimensions (N, obs_dim)");
    }
    const size_t n = obs_dims[0];
    if (n == 0) r.Fail("observations", "has no rows");
    const std::string task = options.task_name.empty() ? "the task" : options.task_name;
    if (options.expected_obs_dim > 0 &&
        obs_dims[1] != static_cast<hsize_t>(options.expected_obs_dim)) {
      r.Fail("observations", "obs_dim " + std::to_string(obs_dims[1]) + " does not fit " + task +
                                 " (obs_dim " + std::to_string(options.expected_obs_dim) + ")");
    }
    size_t obs_dim = 0;
    d.observations = r.ReadFloats("observations", n, &obs_dim, false);

    std::vector<hsize_t> act_dims;
    r.Open("actions", &act_dims);
    size_t act_dim = act_dims.size() == 2 ? act_dims[1] : 1;
    if (options.expected_act_dim > 0 && act_dim != static_cast<size_t>(options.expected_act_dim)) {
      r.Fail("actions", "act_dim " + std::to_string(act_dim) + " does not fit " + task +
                            " (act_dim " + std::to_string(options.expected_act_dim) + ")");
    }
    act_dim = 0;
    d.actions = r.ReadFloats("actions", n, &act_dim, /*allow_1d=*/act_dims.size() == 1);
    size_t one = 1;
    d.rewards = r.ReadFloats("rewards", n, &one, true);
    if (r.Exists("dense_rewards")) {
      one = 1;
      d.dense_rewards = r.ReadFloats("dense_rewards", n, &one, true);
    }
    d.terminals = r.ReadFlags("terminals", n);
    d.timeouts = r.ReadFlags("timeouts", n);
    if (r.Exists("next_observations")) {
      size_t cols = obs_dim;
      d.next_observations = r.ReadFloats("next_observations", n, &cols, false);
    } else {
      derive_next = true;
    }
    d.obs_dim = static_cast<int>(obs_dim);
    d.act_dim = static_cast<int>(act_dim);
    if (auto v = r.IntAttribute("obs_dim"); v && *v != d.obs_dim) {
      r.Fail("obs_dim", "attribute says " + std::to_string(*v) + " but observations have " +
                            std::to_string(d.obs_dim) + " columns");
    }
    if (auto v = r.IntAttribute("act_dim"); v && *v != d.act_dim) {
      r.Fail("act_dim", "attribute says " + std::to_string(*v) + " but actions have " +
                            std::to_string(d.act_dim) + " columns");
    }
    d.task = r.StringAttribute("task").value_or("");
    d.source = r.StringAttribute("source").value_or("");
    d.episode_returns = r.DoublesAttribute("episode_returns");
    if (!r.unchecked().empty()) {
      std::string names;
      for (const std::string& n : r.unchecked()) names += (names.empty() ? "" : ", ") + n;
      spdlog::warn(
          "{}: no checksum on dataset(s) {} (written before checksums, or by another "
          "tool); loaded without verifying them",
          path, names);
    }
  }
  if (derive_next) {
    DeriveNextObservations(&d);
    d.episode_returns.clear();  // episodes may have lost their last step
    if (d.size() == 0) {
      throw Error(ErrorCode::kDataFile, path +
                                            ": field 'next_observations': missing, and no step "
                                            "has a successor to derive it from");
    }
  }
  Validate(d, path);
  const size_t episodes = d.Episodes().size();
  if (d.episode_returns.empty()) {
    d.episode_returns = d.ComputeEpisodeReturns();
  } else if (d.episode_returns.size() != episodes) {
    throw Error(ErrorCode::kDataFile, path + ": field 'episode_returns': has " +
                                          std::to_string(d.episode_returns.size()) +
                                          " values for " + std::to_string(episodes) + " episodes");
  }
  return d;
}

}  // namespace apprentice::demos
