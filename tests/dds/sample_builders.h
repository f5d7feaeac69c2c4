// Well-formed samples of every topic type, for DDS tests and the peer process. Each builder
// owns the memory its sample's sequences point into; keep it alive while the sample is used.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/dds/sequence.h"
#include "core/dds/topics.h"

namespace apprentice::testing {

// A chunk of `steps` steps of a Hopper-sized environment, ending an episode by truncation at
// the last step when `truncate_last`.
struct ChunkBuilder {
  uint32_t obs_dim = 11, act_dim = 3, steps = 8;
  std::vector<float> obs, act, rew, dense, logp, bnext;
  std::vector<uint8_t> flags;
  std::vector<uint32_t> boundaries;
  dds::TrajectoryChunk chunk{};

  dds::TrajectoryChunk& Build(float base = 0.0f, bool truncate_last = false) {
    obs.resize(size_t{steps} * obs_dim);
    act.resize(size_t{steps} * act_dim);
    rew.assign(steps, 0.0f);
    dense.resize(steps);
    flags.assign(steps, 0);
    for (size_t i = 0; i < obs.size(); ++i) obs[i] = base + 0.001f * static_cast<float>(i);
    for (size_t i = 0; i < act.size(); ++i) act[i] = std::sin(base + static_cast<float>(i));
    for (uint32_t t = 0; t < steps; ++t) dense[t] = base + static_cast<float>(t);
    flags[0] = apprentice_msg_kStepFirst;
    if (truncate_last) flags[steps - 1] |= apprentice_msg_kStepTruncated;
    boundaries = {steps - 1};
    bnext.assign(obs_dim, base + 1.0f);
    chunk = {};
    chunk.policy_version = 7;
    chunk.env_index = 1;
    chunk.episode_id = 42;
    chunk.obs_dim = obs_dim;
    chunk.act_dim = act_dim;
    chunk.num_steps = steps;
    dds::Borrow(chunk.observations, obs);
    dds::Borrow(chunk.actions, act);
    dds::Borrow(chunk.rewards, rew);
    dds::Borrow(chunk.dense_rewards, dense);
    dds::Borrow(chunk.behaviour_log_probs, logp);
    dds::Borrow(chunk.step_flags, flags);
    dds::Borrow(chunk.boundary_steps, boundaries);
    dds::Borrow(chunk.boundary_next_observations, bnext);
    return chunk;
  }
};

struct WeightsBuilder {
  std::vector<float> params, mean, var;
  std::string layout = "pi.l0.w[64x11] pi.l0.b[64]";
  dds::PolicyWeights weights{};

  dds::PolicyWeights& Build(uint64_t version, size_t num_params = 1000) {
    params.resize(num_params);
    for (size_t i = 0; i < num_params; ++i) params[i] = static_cast<float>(i % 97) * 0.01f;
    mean.assign(11, 0.5f);
    var.assign(11, 2.0f);
    weights = {};
    weights.version = version;
    dds::SetString(weights.algorithm, "ddpgfd");
    weights.layout_hash = 1234;
    weights.layout = layout.data();
    dds::Borrow(weights.parameters, params);
    dds::Borrow(weights.obs_mean, mean);
    dds::Borrow(weights.obs_var, var);
    weights.obs_count = 10;
    return weights;
  }
};

struct DiscriminatorWeightsBuilder {
  std::vector<float> params{0.1f, 0.2f, 0.3f}, mean, var;
  std::string layout = "d.l0.w[3x1]";
  dds::DiscriminatorWeights weights{};
  dds::DiscriminatorWeights& Build(uint64_t version) {
    weights = {};
    weights.version = version;
    weights.layout = layout.data();
    dds::Borrow(weights.parameters, params);
    dds::Borrow(weights.input_mean, mean);
    dds::Borrow(weights.input_var, var);
    return weights;
  }
};

// A reply with batch 2, sequence_length 3 (2 transitions), obs 11, act 3.
struct ReplyBuilder {
  uint32_t batch = 2, rows = 3, obs_dim = 11, act_dim = 3;
  std::vector<uint64_t> keys, versions;
  std::vector<float> probs, weights, obs, act, rew, dense, logp;
  std::vector<uint8_t> demo, flags;
  std::vector<uint32_t> lengths;
  dds::SampleReply reply{};
  dds::SampleReply& Build(uint64_t request_id) {
    const uint32_t steps = rows - 1;
    keys = {10, 20};
    versions = {1, 1};
    probs = {0.25f, 0.5f};
    weights = {1.0f, 0.7f};
    demo = {1, 0};
    lengths = {2, 1};
    obs.assign(size_t{batch} * rows * obs_dim, 0.5f);
    act.assign(size_t{batch} * steps * act_dim, 0.1f);
    rew.assign(size_t{batch} * steps, 1.0f);
    dense.assign(size_t{batch} * steps, 2.0f);
    flags.assign(size_t{batch} * steps, 0);
    reply = {};
    reply.request_id = request_id;
    dds::SetString(reply.requester_id, "learner-0");
    reply.status = apprentice_msg_SAMPLE_OK;
    dds::SetString(reply.table, "prioritized");
    reply.batch_size = batch;
    reply.sequence_length = rows;
    reply.obs_dim = obs_dim;
    reply.act_dim = act_dim;
    dds::Borrow(reply.keys, keys);
    dds::Borrow(reply.probabilities, probs);
    dds::Borrow(reply.importance_weights, weights);
    dds::Borrow(reply.is_demo, demo);
    dds::Borrow(reply.lengths, lengths);
    dds::Borrow(reply.policy_versions, versions);
    dds::Borrow(reply.observations, obs);
    dds::Borrow(reply.actions, act);
    dds::Borrow(reply.rewards, rew);
    dds::Borrow(reply.dense_rewards, dense);
    dds::Borrow(reply.behaviour_log_probs, logp);
    dds::Borrow(reply.step_flags, flags);
    return reply;
  }
};

struct PriorityBuilder {
  std::vector<uint64_t> keys{10, 20, 30};
  std::vector<float> priorities{0.5f, 1.5f, 0.01f};
  dds::PriorityUpdate update{};
  dds::PriorityUpdate& Build() {
    update = {};
    dds::SetString(update.table, "prioritized");
    update.learner_updates = 99;
    dds::Borrow(update.keys, keys);
    dds::Borrow(update.priorities, priorities);
    return update;
  }
};

inline dds::SampleRequest MakeRequest(uint64_t id) {
  dds::SampleRequest r{};
  r.request_id = id;
  dds::SetString(r.table, "prioritized");
  r.batch_size = 256;
  r.sequence_length = 11;
  r.timeout_ms = 500;
  return r;
}

inline dds::EpisodeResult MakeEpisode() {
  dds::EpisodeResult e{};
  e.policy_version = 3;
  e.dense_return = 812.5;
  e.sparse_return = 4;
  e.length = 1000;
  return e;
}

inline dds::Control MakeControl(apprentice_msg_ControlCommand command) {
  dds::Control c{};
  c.command = command;
  return c;
}

}  // namespace apprentice::testing
