# What every process main shares: common options, control commands, the run config topic, rates.
apprentice_library(apprentice_runtime
  SOURCES process_options.cc process_main.cc config_check.cc resume.cc control_listener.cc run_config_channel.cc
  DEPS apprentice_dds apprentice_common CLI11::CLI11)
