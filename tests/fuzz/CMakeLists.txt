# libFuzzer targets (APPRENTICE_FUZZ=ON, clang; run them with scripts/fuzz.sh). Each links only
# the libraries its reader needs, so the fuzz tree builds a fraction of the project.

# apprentice_fuzzer(NAME SOURCES ... DEPS ...): a libFuzzer binary, written to build/fuzz.
function(apprentice_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} apprentice_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set_property(GLOBAL APPEND PROPERTY apprentice_fuzzers ${name})
endfunction()

# learner/checkpoint_file.cc alone: the learner library would pull in every algorithm.
set(learner_checkpoint ${PROJECT_SOURCE_DIR}/learner/checkpoint_file.cc)

apprentice_fuzzer(fuzz_config SOURCES fuzz_config.cc DEPS apprentice_common)
apprentice_fuzzer(fuzz_demos_reader SOURCES fuzz_demos_reader.cc DEPS apprentice_demos)
apprentice_fuzzer(fuzz_learner_checkpoint SOURCES fuzz_learner_checkpoint.cc ${learner_checkpoint}
  DEPS apprentice_nets apprentice_runtime)
apprentice_fuzzer(fuzz_replay_checkpoint SOURCES fuzz_replay_checkpoint.cc DEPS apprentice_replay)
apprentice_fuzzer(fuzz_policy_file SOURCES fuzz_policy_file.cc DEPS apprentice_policy)
apprentice_fuzzer(fuzz_dds_validation SOURCES fuzz_dds_validation.cc DEPS apprentice_dds)
apprentice_fuzzer(fuzz_chunk_validation SOURCES fuzz_chunk_validation.cc DEPS apprentice_replay)
apprentice_fuzzer(fuzz_discriminator_state SOURCES fuzz_discriminator_state.cc
  DEPS apprentice_discriminator_training)

# The seed corpus generator (tests/fuzz/corpus/ was made with it): a plain program.
add_executable(apprentice_fuzz_corpus make_corpus.cc ${learner_checkpoint})
target_link_libraries(apprentice_fuzz_corpus PRIVATE apprentice_demos apprentice_policy
  apprentice_replay apprentice_dds apprentice_nets apprentice_runtime apprentice_flags)
set_target_properties(apprentice_fuzz_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)

get_property(fuzzers GLOBAL PROPERTY apprentice_fuzzers)
add_custom_target(apprentice_fuzzers DEPENDS ${fuzzers})
