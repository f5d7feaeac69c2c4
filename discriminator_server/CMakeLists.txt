# The discriminator process: the DDS loop and checkpoint files around core/discriminator's
# trainer, and a thin main.
apprentice_library(apprentice_discriminator
  SOURCES server.cc
  DEPS apprentice_discriminator_training apprentice_shaping apprentice_demos apprentice_runtime apprentice_envs
       apprentice_nets apprentice_dds)
apprentice_executable(apprentice-discriminator SOURCES main.cc DEPS apprentice_discriminator CLI11::CLI11)
