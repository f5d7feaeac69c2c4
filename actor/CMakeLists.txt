# The actor process: batched rollouts, exploration, chunk publication, evaluation mode.
apprentice_library(apprentice_actor
  SOURCES actor_settings.cc exploration.cc chunk_assembler.cc weights_follower.cc actor.cc evaluator.cc
  DEPS apprentice_policy apprentice_envs apprentice_runtime apprentice_dds apprentice_replay_shards)
apprentice_executable(apprentice-actor SOURCES main.cc DEPS apprentice_actor)
