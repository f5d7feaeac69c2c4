#include "learner/checkpoint_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"
#include "core/runtime/process_options.h"

namespace apprentice::learner {
namespace {

constexpr char kMagic[8] = {'A', 'P', 'L', 'R', 'N', 'C', 'K', '1'};
constexpr uint32_t kFormatVersion = 1;
constexpr size_t kHeaderSize = 8 + 4 + 4 + 8;
constexpr uint64_t kFnvOffset = 1469598103934665603ULL;

enum RecordType : uint8_t { kU64 = 1, kF64 = 2, kString = 3, kFloats = 4 };

uint64_t Checksum(const char* data, size_t size) {
  uint64_t hash = kFnvOffset;
  for (size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= 1099511628211ULL;
  }
  return hash;
}

template <typename T>
void Append(std::vector<char>& out, const T& value) {
  const char* p = reinterpret_cast<const char*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

}  // namespace

void CheckpointWriter::Put(std::string_view name, uint8_t type, const void* data, size_t size) {
  Append(payload_, static_cast<uint32_t>(name.size()));
  payload_.insert(payload_.end(), name.begin(), name.end());
  Append(payload_, type);
  Append(payload_, static_cast<uint64_t>(size));
  const char* p = static_cast<const char*>(data);
  payload_.insert(payload_.end(), p, p + size);
  ++count_;
}

void CheckpointWriter::PutU64(std::string_view name, uint64_t value) {
  Put(name, kU64, &value, sizeof value);
}
void CheckpointWriter::PutF64(std::string_view name, double value) {
  Put(name, kF64, &value, sizeof value);
}
void CheckpointWriter::PutString(std::string_view name, std::string_view value) {
  Put(name, kString, value.data(), value.size());
}
void CheckpointWriter::PutFloats(std::string_view name, std::span<const float> values) {
  Put(name, kFloats, values.data(), values.size_bytes());
}

void CheckpointWriter::PutWeights(std::string_view name, const nets::Parameters& params) {
  const std::string n(name);
  PutString(n + ".layout", params.layout().ToString());
  PutU64(n + ".hash", params.layout().Hash());
  PutFloats(n + ".values",
            std::span<const float>(params.value_data(), static_cast<size_t>(params.size())));
}

void CheckpointWriter::PutOptimiser(std::string_view name, const nets::OptimiserState& s) {
  const std::string n(name);
  PutString(n + ".kind", s.kind);
  PutString(n + ".layout", s.layout);
  PutU64(n + ".hash", s.layout_hash);
  PutU64(n + ".step", static_cast<uint64_t>(s.step));
  PutFloats(n + ".values", s.values);
}

void CheckpointWriter::PutNormaliser(std::string_view name, const nets::NormaliserState& s) {
  const std::string n(name);
  PutFloats(n + ".mean", s.mean);
  PutFloats(n + ".var", s.var);
  PutF64(n + ".count", s.count);
}

void CheckpointWriter::WriteTo(const std::string& path) const {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec)
      throw Error(ErrorCode::kIo,
                  path + ": learner checkpoint: cannot create directory: " + ec.message());
  }
  std::vector<char> head;
  head.insert(head.end(), kMagic, kMagic + 8);
  Append(head, kFormatVersion);
  Append(head, count_);
  Append(head, static_cast<uint64_t>(payload_.size()));
  const uint64_t checksum = Checksum(payload_.data(), payload_.size());

  WriteFileAtomically(
      path, {std::string_view(head.data(), head.size()),
             std::string_view(payload_.data(), payload_.size()),
             std::string_view(reinterpret_cast<const char*>(&checksum), sizeof checksum)});
}

CheckpointReader CheckpointReader::ReadFrom(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open learner checkpoint");
  const std::vector<char> file((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
  auto corrupt = [&](const std::string& what) {
    throw Error(ErrorCode::kCorrupt, path + ": learner checkpoint: " + what);
  };
  if (file.size() < kHeaderSize + 8)
    corrupt("truncated (" + std::to_string(file.size()) + " bytes)");
  if (std::memcmp(file.data(), kMagic, 8) != 0) corrupt("bad magic: not a learner checkpoint");
  uint32_t version = 0, count = 0;
  uint64_t payload = 0;
  std::memcpy(&version, file.data() + 8, 4);
  std::memcpy(&count, file.data() + 12, 4);
  std::memcpy(&payload, file.data() + 16, 8);
  if (version != kFormatVersion) corrupt("unknown format version " + std::to_string(version));
  if (payload != file.size() - kHeaderSize - 8) {
    corrupt("truncated or padded: header says " + std::to_string(payload) +
            " payload bytes, file has " + std::to_string(file.size() - kHeaderSize - 8));
  }
  const char* body = file.data() + kHeaderSize;
  uint64_t stored = 0;
  std::memcpy(&stored, body + payload, sizeof stored);
  if (Checksum(body, payload) != stored) corrupt("checksum mismatch");

  CheckpointReader reader;
  reader.path_ = path;
  size_t pos = 0;
  // n comes from the file: compare it with what is left, never pos + n, which can wrap.
  auto need = [&](uint64_t n) {
    if (n > payload - pos) corrupt("record runs past the payload");
  };
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t name_len = 0;
    need(4);
    std::memcpy(&name_len, body + pos, 4);
    pos += 4;
    need(name_len);
    std::string name(body + pos, name_len);
    pos += name_len;
    Record rec;
    need(1 + 8);
    rec.type = static_cast<uint8_t>(body[pos]);
    pos += 1;
    uint64_t size = 0;
    std::memcpy(&size, body + pos, 8);
    pos += 8;
    need(size);
    rec.bytes.assign(body + pos, size);
    pos += size;
    reader.records_[std::move(name)] = std::move(rec);
  }
  if (pos != payload) corrupt("trailing bytes after the last record");
  return reader;
}

bool CheckpointReader::Has(std::string_view name) const {
  return records_.find(name) != records_.end();
}

const CheckpointReader::Record& CheckpointReader::Find(std::string_view name, uint8_t type) const {
  const auto it = records_.find(name);
  if (it == records_.end())
    throw Error(ErrorCode::kCorrupt,
                path_ + ": learner checkpoint: no record '" + std::string(name) + "'");
  if (it->second.type != type)
    throw Error(ErrorCode::kCorrupt, path_ + ": learner checkpoint: record '" + std::string(name) +
                                         "' has another type");
  return it->second;
}

uint64_t CheckpointReader::GetU64(std::string_view name) const {
  const Record& r = Find(name, kU64);
  if (r.bytes.size() != 8)
    throw Error(ErrorCode::kCorrupt, path_ + ": record '" + std::string(name) + "' is not 8 bytes");
  uint64_t v = 0;
  std::memcpy(&v, r.bytes.data(), 8);
  return v;
}

double CheckpointReader::GetF64(std::string_view name) const {
  const Record& r = Find(name, kF64);
  if (r.bytes.size() != 8)
    throw Error(ErrorCode::kCorrupt, path_ + ": record '" + std::string(name) + "' is not 8 bytes");
  double v = 0;
  std::memcpy(&v, r.bytes.data(), 8);
  return v;
}

std::string CheckpointReader::GetString(std::string_view name) const {
  return Find(name, kString).bytes;
}

std::vector<float> CheckpointReader::GetFloats(std::string_view name) const {
  const Record& r = Find(name, kFloats);
  if (r.bytes.size() % sizeof(float) != 0)
    throw Error(ErrorCode::kCorrupt,
                path_ + ": record '" + std::string(name) + "' is not a float array");
  std::vector<float> v(r.bytes.size() / sizeof(float));
  if (!v.empty()) std::memcpy(v.data(), r.bytes.data(), r.bytes.size());  // data() may be null
  return v;
}

void CheckpointReader::GetWeights(std::string_view name, nets::Parameters& params) const {
  const std::string n(name);
  const std::vector<float> values = GetFloats(n + ".values");
  nets::ImportWeights(GetString(n + ".layout"), GetU64(n + ".hash"), values, params,
                      path_ + " " + n);
}

nets::OptimiserState CheckpointReader::GetOptimiser(std::string_view name) const {
  const std::string n(name);
  nets::OptimiserState s;
  s.kind = GetString(n + ".kind");
  s.layout = GetString(n + ".layout");
  s.layout_hash = GetU64(n + ".hash");
  s.step = static_cast<int64_t>(GetU64(n + ".step"));
  s.values = GetFloats(n + ".values");
  return s;
}

nets::NormaliserState CheckpointReader::GetNormaliser(std::string_view name) const {
  const std::string n(name);
  nets::NormaliserState s;
  s.mean = GetFloats(n + ".mean");
  s.var = GetFloats(n + ".var");
  s.count = GetF64(n + ".count");
  return s;
}

std::string DefaultCheckpointPath(const Config& config, std::string_view component) {
  const std::string dir = config.Get<std::string>("run.dir", "runs/" + runtime::RunName(config));
  return (std::filesystem::path(dir) / "checkpoints" / (std::string(component) + ".ckpt")).string();
}

}  // namespace apprentice::learner
