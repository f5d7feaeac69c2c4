# The learner: the algorithm table and the one learner loop, common infrastructure (sampling
# with prefetch, weights and stats publication, checkpoint files), the off-policy actor–critic
# steps in ddpgfd/, the on-policy steps in pofd/, and the thin process main.
# What both families publish and save the same way, linked by both (pofd/ is built next).
apprentice_library(apprentice_learner_common
  SOURCES weights_publisher.cc checkpoint_file.cc
  DEPS apprentice_nets apprentice_dds)
add_subdirectory(pofd)
apprentice_library(apprentice_learner
  SOURCES
    sample_client.cc
    sharded_sample_client.cc
    learner_stats.cc
    ddpgfd/settings.cc
    ddpgfd/targets.cc
    ddpgfd/agent.cc
    ddpgfd/sequence_shaping.cc
    ddpgfd/replay_step.cc
    learner_loop.cc
    algorithms.cc
    learner.cc
  DEPS apprentice_learner_common apprentice_learner_pofd apprentice_replay_data apprentice_replay_shards apprentice_shaping apprentice_policy apprentice_envs apprentice_nets apprentice_runtime apprentice_dds
       Threads::Threads)
apprentice_executable(apprentice-learner SOURCES main.cc DEPS apprentice_learner CLI11::CLI11)
