#include "core/policy/policy_file.h"

#include "core/common/checksummed_file.h"
#include "core/nets/serialisation.h"

namespace apprentice::policy {
namespace {
constexpr std::string_view kMagic = "APPOLICY";
constexpr uint32_t kVersion = 1;
}  // namespace

void SavePolicySnapshot(const std::string& path, const PolicySnapshot& s) {
  PayloadWriter w;
  w.Put<uint64_t>(s.version);
  w.PutBytes(s.algorithm);
  w.PutBytes(s.layout);
  w.Put<uint64_t>(s.layout_hash);
  w.PutVector(s.values);
  w.PutVector(s.obs_stats.mean);
  w.PutVector(s.obs_stats.var);
  w.Put<double>(s.obs_stats.count);
  WriteChecksummedFile(path, kMagic, kVersion, w.str());
}

PolicySnapshot LoadPolicySnapshot(const std::string& path) {
  const std::string payload = ReadChecksummedFile(path, kMagic, kVersion);
  PayloadReader r(payload, path);
  PolicySnapshot s;
  s.version = r.Get<uint64_t>();
  s.algorithm = r.GetBytes();
  s.layout = r.GetBytes();
  s.layout_hash = r.Get<uint64_t>();
  r.GetVector(s.values);
  r.GetVector(s.obs_stats.mean);
  r.GetVector(s.obs_stats.var);
  s.obs_stats.count = r.Get<double>();
  return s;
}

PolicySnapshot SnapshotOf(const ActingPolicy& policy, uint64_t version, const std::string& algorithm) {
  PolicySnapshot s;
  s.version = version;
  s.algorithm = algorithm;
  auto flat = nets::ExportWeights(policy.parameters());
  s.layout = std::move(flat.layout);
  s.layout_hash = flat.layout_hash;
  s.values = std::move(flat.values);
  if (policy.normaliser().count() > 0) s.obs_stats = policy.normaliser().state();
  return s;
}

void LoadInto(const PolicySnapshot& s, ActingPolicy& policy) {
  policy.Load(s.layout, s.layout_hash, s.values, s.obs_stats.mean.empty() ? nullptr : &s.obs_stats);
}

}  // namespace apprentice::policy
