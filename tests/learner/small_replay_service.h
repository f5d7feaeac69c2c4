// A small replay service config for the learner's sample-client tests: Hopper sizes (obs 11,
// act 3), one prioritized table that serves once 16 steps are in, requests held at most 300 ms.
#pragma once

#include <chrono>

#include "replay_server/replay_service.h"

namespace apprentice::testing {

inline replay::ReplayServiceConfig SmallReplayServiceConfig() {
  using namespace std::chrono_literals;
  replay::ReplayServiceConfig c;
  c.obs_dim = 11;
  c.act_dim = 3;
  replay::TableOptions t;
  t.name = "prioritized";
  t.obs_dim = 11;
  t.act_dim = 3;
  t.capacity = 10000;
  t.rate_limiter.min_size_to_sample = 16;
  c.tables.push_back(t);
  c.max_request_wait = 300ms;
  return c;
}

}  // namespace apprentice::testing
