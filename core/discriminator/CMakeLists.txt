# POfD's discriminator training without DDS: its settings (the `discriminator` config section)
# and the trainer (window, loss, updates, state). The discriminator server and the learner's
# local discriminator mode both link it.
apprentice_library(apprentice_discriminator_training
  SOURCES settings.cc trainer.cc
  DEPS apprentice_shaping apprentice_demos apprentice_envs apprentice_nets apprentice_common)
