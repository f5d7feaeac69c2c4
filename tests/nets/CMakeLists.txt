apprentice_test(nets_test
  SOURCES gradient_check.cc mlp_test.cc heads_test.cc losses_test.cc optimiser_test.cc
          serialisation_test.cc state_payload_test.cc normaliser_test.cc
  DEPS apprentice_nets LABELS unit TIMEOUT 120)

# The benchmark behind scripts/bench.sh nets (not a test: it takes ~30 s and needs a quiet core).
apprentice_executable(nets_bench SOURCES nets_bench.cc DEPS apprentice_nets apprentice_float_environment)

# Counts heap allocations of the training hot loop: malloc calls from the statically linked
# apprentice_nets objects are wrapped (see allocation_test.cc).
apprentice_test(nets_allocation_test SOURCES allocation_test.cc gradient_check.cc
  DEPS apprentice_nets LABELS unit TIMEOUT 60)
target_link_options(nets_allocation_test PRIVATE -Wl,--wrap=malloc)
