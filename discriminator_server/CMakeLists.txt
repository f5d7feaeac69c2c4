# The discriminator process: a library with the training and the DDS loop, and a thin main.
apprentice_library(apprentice_discriminator
  SOURCES settings.cc trainer.cc server.cc
  DEPS apprentice_shaping apprentice_demos apprentice_runtime apprentice_envs apprentice_nets apprentice_dds)
apprentice_executable(apprentice-discriminator SOURCES main.cc DEPS apprentice_discriminator CLI11::CLI11)
