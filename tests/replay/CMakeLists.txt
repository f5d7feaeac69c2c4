# Replay server tests: one binary per source file of replay_server/.
foreach(name sum_tree min_tree prioritized_selector uniform_selector beta_schedule
             chunk_validation step_storage rate_limiter shard_fairness table priority_bounds
             checkpoint)
  apprentice_test(replay_${name}_test SOURCES ${name}_test.cc DEPS apprentice_replay
    LABELS unit TIMEOUT 60)
endforeach()
# Tables used from several threads at once (parallel samples, inserts, updates, checkpoints).
apprentice_test(replay_table_concurrency_test SOURCES table_concurrency_test.cc
  DEPS apprentice_replay LABELS unit TIMEOUT 120)
apprentice_test(replay_service_test SOURCES replay_service_test.cc DEPS apprentice_replay_service
  LABELS unit TIMEOUT 60)
# Two shards of one run over loopback DDS: the run-wide rate limiter.
apprentice_test(replay_shards_test SOURCES replay_shards_test.cc
  DEPS apprentice_replay_service apprentice_replay_shards LABELS unit TIMEOUT 60)

# Across processes: the real server, a fake actor and a fake learner over loopback DDS.
apprentice_executable(replay_fake_actor SOURCES replay_fake_actor.cc DEPS apprentice_dds CLI11::CLI11)
apprentice_executable(replay_fake_learner SOURCES replay_fake_learner.cc DEPS apprentice_dds CLI11::CLI11)
apprentice_test(replay_process_test SOURCES replay_process_test.cc
  DEPS apprentice_dds apprentice_demos LABELS integration TIMEOUT 120)
target_compile_definitions(replay_process_test PRIVATE
  APPRENTICE_REPLAY_SERVER="$<TARGET_FILE:apprentice-replay-server>"
  APPRENTICE_FAKE_ACTOR="$<TARGET_FILE:replay_fake_actor>"
  APPRENTICE_FAKE_LEARNER="$<TARGET_FILE:replay_fake_learner>")
add_dependencies(replay_process_test apprentice-replay-server replay_fake_actor replay_fake_learner)

# Peers of scripts/bench/replay.sh (publisher, learner, stats watcher).
apprentice_executable(replay_bench_peer SOURCES replay_bench_peer.cc DEPS apprentice_dds CLI11::CLI11)

# scripts/bench.sh replay_checkpoint: full vs incremental checkpoint cost against capacity.
apprentice_executable(replay_checkpoint_bench SOURCES replay_checkpoint_bench.cc DEPS apprentice_replay CLI11::CLI11)
