# Learner tests: unit tests of the update arithmetic and checkpoints, DDS tests of the sample
# client and resume, and the cluster tests that start every process of a run.
apprentice_test(learner_targets_test SOURCES targets_test.cc DEPS apprentice_learner LABELS unit TIMEOUT 60)
apprentice_test(learner_algorithms_test SOURCES algorithms_test.cc DEPS apprentice_learner LABELS unit TIMEOUT 60)
apprentice_test(learner_loop_test SOURCES learner_loop_test.cc DEPS apprentice_learner LABELS integration TIMEOUT 60)
apprentice_test(learner_checkpoint_test SOURCES checkpoint_test.cc DEPS apprentice_learner LABELS unit TIMEOUT 60)
apprentice_test(learner_sample_client_test SOURCES sample_client_test.cc
  DEPS apprentice_learner apprentice_replay_service LABELS integration TIMEOUT 90)
apprentice_test(learner_shard_split_test SOURCES shard_split_test.cc
  DEPS apprentice_replay_shards LABELS unit TIMEOUT 60)
apprentice_test(learner_sharded_sample_client_test SOURCES sharded_sample_client_test.cc
  DEPS apprentice_learner apprentice_replay_service LABELS integration TIMEOUT 90)
apprentice_test(learner_cluster_dense_test SOURCES cluster_dense_test.cc
  DEPS apprentice_learner apprentice_demos LABELS integration TIMEOUT 330)
target_compile_definitions(learner_cluster_dense_test PRIVATE
  APPRENTICE_LEARNER_BIN="$<TARGET_FILE:apprentice-learner>"
  APPRENTICE_ACTOR_BIN="$<TARGET_FILE:apprentice-actor>"
  APPRENTICE_REPLAY_BIN="$<TARGET_FILE:apprentice-replay-server>")
add_dependencies(learner_cluster_dense_test apprentice-learner apprentice-actor apprentice-replay-server)
apprentice_test(learner_cluster_sparse_test SOURCES cluster_sparse_test.cc
  DEPS apprentice_learner apprentice_demos LABELS integration TIMEOUT 340)
target_compile_definitions(learner_cluster_sparse_test PRIVATE
  APPRENTICE_LEARNER_BIN="$<TARGET_FILE:apprentice-learner>"
  APPRENTICE_ACTOR_BIN="$<TARGET_FILE:apprentice-actor>"
  APPRENTICE_REPLAY_BIN="$<TARGET_FILE:apprentice-replay-server>")
add_dependencies(learner_cluster_sparse_test apprentice-learner apprentice-actor apprentice-replay-server)
apprentice_test(learner_process_test SOURCES resume_test.cc
  DEPS apprentice_learner apprentice_demos LABELS integration TIMEOUT 180)
target_compile_definitions(learner_process_test PRIVATE
  APPRENTICE_LEARNER_BIN="$<TARGET_FILE:apprentice-learner>"
  APPRENTICE_ACTOR_BIN="$<TARGET_FILE:apprentice-actor>"
  APPRENTICE_REPLAY_BIN="$<TARGET_FILE:apprentice-replay-server>")
add_dependencies(learner_process_test apprentice-learner apprentice-actor apprentice-replay-server)
apprentice_test(learner_configs_test SOURCES configs_test.cc
  DEPS apprentice_learner apprentice_replay_service LABELS unit TIMEOUT 60)
apprentice_test(learner_shaping_test SOURCES shaping_test.cc DEPS apprentice_learner LABELS unit TIMEOUT 60)
apprentice_test(learner_shaping_process_test SOURCES shaping_process_test.cc
  DEPS apprentice_learner apprentice_demos LABELS integration TIMEOUT 180)
target_compile_definitions(learner_shaping_process_test PRIVATE
  APPRENTICE_LEARNER_BIN="$<TARGET_FILE:apprentice-learner>"
  APPRENTICE_REPLAY_BIN="$<TARGET_FILE:apprentice-replay-server>")
add_dependencies(learner_shaping_process_test apprentice-learner apprentice-replay-server)
apprentice_test(learner_backpressure_test SOURCES backpressure_test.cc
  DEPS apprentice_learner LABELS integration TIMEOUT 120)
target_compile_definitions(learner_backpressure_test PRIVATE
  APPRENTICE_ACTOR_BIN="$<TARGET_FILE:apprentice-actor>"
  APPRENTICE_REPLAY_BIN="$<TARGET_FILE:apprentice-replay-server>")
add_dependencies(learner_backpressure_test apprentice-actor apprentice-replay-server)
apprentice_test(learner_replay_stall_test SOURCES replay_stall_test.cc
  DEPS apprentice_learner LABELS integration TIMEOUT 90)
target_compile_definitions(learner_replay_stall_test PRIVATE
  APPRENTICE_ACTOR_BIN="$<TARGET_FILE:apprentice-actor>"
  APPRENTICE_REPLAY_BIN="$<TARGET_FILE:apprentice-replay-server>")
add_dependencies(learner_replay_stall_test apprentice-actor apprentice-replay-server)
# A replay server stopped past the DDS lease: the test reads lease expiry and acknowledgement
# timing, so it runs alone.
set_tests_properties(learner_replay_stall_test PROPERTIES RUN_SERIAL TRUE)
# scripts/bench/learner.sh: the DDPGfD update with the twin critics on one and on two threads.
apprentice_executable(ddpgfd_update_bench SOURCES ddpgfd_update_bench.cc
  DEPS apprentice_learner apprentice_float_environment)
