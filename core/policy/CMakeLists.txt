# The policy network of a run, built identically by learner, actors and tools from the config.
apprentice_library(apprentice_policy SOURCES policy_config.cc acting_policy.cc policy_file.cc
  DEPS apprentice_nets apprentice_envs apprentice_common)
