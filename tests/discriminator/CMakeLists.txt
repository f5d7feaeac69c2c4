# The discriminator: it separates two known distributions, its shaped reward favours expert
# pairs, checkpoints round-trip and corruption is refused (unit); the apprentice-discriminator
# process over DDS with a fake actor: weights versions, stats, checkpoint on SIGTERM, exit codes.
apprentice_test(discriminator_test SOURCES discriminator_test.cc DEPS apprentice_discriminator LABELS unit TIMEOUT 120)
apprentice_test(discriminator_process_test SOURCES discriminator_process_test.cc
  DEPS apprentice_discriminator LABELS integration TIMEOUT 120)
target_compile_definitions(discriminator_process_test PRIVATE
  APPRENTICE_DISCRIMINATOR_BIN="$<TARGET_FILE:apprentice-discriminator>")
add_dependencies(discriminator_process_test apprentice-discriminator)
