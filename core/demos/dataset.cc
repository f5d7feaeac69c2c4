#include "core/demos/dataset.h"

#include <cmath>
#include <type_traits>

#include "core/common/error.h"

namespace apprentice::demos {
namespace {

[[noreturn]] void Fail(std::string_view source, std::string_view field, const std::string& what) {
  throw Error(ErrorCode::kDataFile,
              std::string(source) + ": field '" + std::string(field) + "': " + what);
}

void CheckLength(std::string_view source, std::string_view field, size_t got, size_t want,
                 std::string_view shape) {
  if (got != want) {
    Fail(source, field,
         "has " + std::to_string(got) + " values, expected " + std::to_string(want) + " (" +
             std::string(shape) + ")");
  }
}

// Observations and rewards of every task here stay within |x| <= 1e3 (MuJoCo states, velocities,
// per-step rewards); a magnitude beyond 1e6 is a damaged or mis-scaled file, not data.
constexpr float kMaxMagnitude = 1e6f;

// Every value finite; with bounded, also |value| <= kMaxMagnitude.
void CheckFinite(std::string_view source, std::string_view field, const std::vector<float>& v,
                 size_t row_width, bool bounded = false) {
  for (size_t i = 0; i < v.size(); ++i) {
    const bool finite = std::isfinite(v[i]);
    if (!finite || (bounded && std::abs(v[i]) > kMaxMagnitude)) {
      Fail(source, field,
           std::string(finite ? "value " : "non-finite value ") + std::to_string(v[i]) +
               " at row " + std::to_string(i / row_width) + ", column " +
               std::to_string(i % row_width) +
               (finite ? " (index " + std::to_string(i) + ") is beyond the bound |x| <= 1e6"
                       : " (index " + std::to_string(i) + ")"));
    }
  }
}

void CheckFlags(std::string_view source, std::string_view field, const std::vector<uint8_t>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] > 1) {
      Fail(source, field,
           "value " + std::to_string(v[i]) + " at row " + std::to_string(i) +
               " is not a flag (0 or 1)");
    }
  }
}

}  // namespace

std::vector<Episode> DemoDataset::Episodes() const {
  std::vector<Episode> episodes;
  size_t begin = 0;
  const size_t n = size();
  for (size_t row = 0; row < n; ++row) {
    const bool term = terminals[row] != 0;
    const bool trunc = timeouts[row] != 0;
    if (term || trunc || row + 1 == n) {
      Episode e;
      e.begin = begin;
      e.end = row + 1;
      e.terminated = term;
      e.truncated = !term;  // a timeout, or the data ends mid-episode: both bootstrap
      episodes.push_back(e);
      begin = row + 1;
    }
  }
  return episodes;
}

std::vector<double> DemoDataset::ComputeEpisodeReturns() const {
  const std::vector<float>& r = dense_rewards.empty() ? rewards : dense_rewards;
  std::vector<double> returns;
  for (const Episode& e : Episodes()) {
    double sum = 0.0;
    for (size_t row = e.begin; row < e.end; ++row) sum += r[row];
    returns.push_back(sum);
  }
  return returns;
}

void Validate(const DemoDataset& d, std::string_view source) {
  if (d.obs_dim <= 0) Fail(source, "observations", "obs_dim must be positive");
  if (d.act_dim <= 0) Fail(source, "actions", "act_dim must be positive");
  const size_t n = d.size();
  if (n == 0) Fail(source, "rewards", "the dataset has no rows");
  const size_t od = static_cast<size_t>(d.obs_dim);
  const size_t ad = static_cast<size_t>(d.act_dim);
  CheckLength(source, "observations", d.observations.size(), n * od, "N x obs_dim");
  CheckLength(source, "actions", d.actions.size(), n * ad, "N x act_dim");
  CheckLength(source, "terminals", d.terminals.size(), n, "N");
  CheckLength(source, "timeouts", d.timeouts.size(), n, "N");
  CheckLength(source, "next_observations", d.next_observations.size(), n * od, "N x obs_dim");
  if (!d.dense_rewards.empty())
    CheckLength(source, "dense_rewards", d.dense_rewards.size(), n, "N");
  CheckFinite(source, "observations", d.observations, od, true);
  CheckFinite(source, "actions", d.actions, ad);
  CheckFinite(source, "rewards", d.rewards, 1, true);
  CheckFinite(source, "dense_rewards", d.dense_rewards, 1, true);
  CheckFinite(source, "next_observations", d.next_observations, od, true);
  CheckFlags(source, "terminals", d.terminals);
  CheckFlags(source, "timeouts", d.timeouts);
  for (double r : d.episode_returns) {
    if (!std::isfinite(r)) Fail(source, "episode_returns", "non-finite return");
  }
}

DemoDataset FirstEpisodes(const DemoDataset& data, int episodes) {
  const auto eps = data.Episodes();
  if (episodes <= 0 || static_cast<size_t>(episodes) >= eps.size()) return data;
  const size_t rows = eps[episodes - 1].end;
  DemoDataset out;
  out.task = data.task;
  out.source = data.source;
  out.obs_dim = data.obs_dim;
  out.act_dim = data.act_dim;
  auto take = [rows](const auto& v, size_t width) {
    return std::remove_cvref_t<decltype(v)>(v.begin(),
                                            v.begin() + static_cast<std::ptrdiff_t>(rows * width));
  };
  out.observations = take(data.observations, data.obs_dim);
  out.actions = take(data.actions, data.act_dim);
  out.rewards = take(data.rewards, 1);
  if (!data.dense_rewards.empty()) out.dense_rewards = take(data.dense_rewards, 1);
  out.terminals = take(data.terminals, 1);
  out.timeouts = take(data.timeouts, 1);
  out.next_observations = take(data.next_observations, data.obs_dim);
  if (data.episode_returns.size() >= static_cast<size_t>(episodes))
    out.episode_returns.assign(data.episode_returns.begin(),
                               data.episode_returns.begin() + episodes);
  return out;
}

}  // namespace apprentice::demos
