apprentice_test(actor_unit_test SOURCES actor_unit_test.cc DEPS apprentice_actor LABELS unit)
apprentice_test(actor_process_test SOURCES actor_process_test.cc DEPS apprentice_actor
  LABELS integration TIMEOUT 240)
target_compile_definitions(actor_process_test PRIVATE APPRENTICE_ACTOR="$<TARGET_FILE:apprentice-actor>")
add_dependencies(actor_process_test apprentice-actor)
if(APPRENTICE_BUILD_BENCHMARKS)
  apprentice_executable(actor_raw_step_bench SOURCES raw_step_bench.cc DEPS apprentice_envs CLI11::CLI11)
endif()
