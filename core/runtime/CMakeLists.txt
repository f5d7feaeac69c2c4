# What every process main shares: common options, control commands, the run config topic, rates.
# The float environment (flush denormals) is its own library so that benchmarks and tests that
# need nothing else of the runtime can set it too.
apprentice_library(apprentice_float_environment SOURCES float_environment.cc DEPS ${CMAKE_DL_LIBS})
apprentice_library(apprentice_runtime
  SOURCES process_options.cc process_main.cc control_listener.cc run_config_channel.cc
  DEPS apprentice_float_environment apprentice_dds apprentice_common CLI11::CLI11)
