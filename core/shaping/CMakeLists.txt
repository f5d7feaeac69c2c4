# POfD reward shaping shared by every learner: r' = w·r − λ1·log D_w(s, a) in logit space, the
# discriminator model as learners and the discriminator server build it, and the DDS follower of
# the newest discriminator weights.
apprentice_library(apprentice_shaping
  SOURCES reward_shaping.cc discriminator_model.cc discriminator_follower.cc
  DEPS apprentice_nets apprentice_dds apprentice_envs apprentice_common)
