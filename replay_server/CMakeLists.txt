# Replay server: the table library (no DDS) and, when core/dds is there, the service and process.
apprentice_library(apprentice_replay
  SOURCES
    sum_tree.cc
    min_tree.cc
    prioritized_selector.cc
    uniform_selector.cc
    beta_schedule.cc
    step_storage.cc
    rate_limiter.cc
    shard_fairness.cc
    table.cc
    checkpoint.cc
  DEPS apprentice_replay_data apprentice_common apprentice_demos Threads::Threads)

# The DDS edge and the process (core/dds and core/runtime are built by now).
apprentice_library(apprentice_replay_service
  SOURCES replay_service.cc
  DEPS apprentice_replay apprentice_replay_shards apprentice_dds apprentice_runtime apprentice_envs)
apprentice_executable(apprentice-replay-server
  SOURCES main.cc
  DEPS apprentice_replay_service apprentice_replay_shards CLI11::CLI11)
