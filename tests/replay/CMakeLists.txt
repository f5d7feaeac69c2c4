# Replay server tests: one binary per source file of replay_server/.
foreach(name sum_tree min_tree prioritized_selector uniform_selector beta_schedule
             chunk_validation step_storage rate_limiter table checkpoint queue_table)
  apprentice_test(replay_${name}_test SOURCES ${name}_test.cc DEPS apprentice_replay
    LABELS unit TIMEOUT 60)
endforeach()
apprentice_test(replay_service_test SOURCES replay_service_test.cc DEPS apprentice_replay_service
  LABELS unit TIMEOUT 60)
