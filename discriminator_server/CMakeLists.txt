# The discriminator process: a library with the training and the DDS loop, and a thin main.
apprentice_library(apprentice_discriminator
  SOURCES settings.cc trainer.cc server.cc
  DEPS apprentice_shaping apprentice_demos apprentice_runtime apprentice_envs apprentice_nets apprentice_dds)
apprentice_executable(apprentice-discriminator SOURCES main.cc DEPS apprentice_discriminator CLI11::CLI11)

# TEMPORARY, until learner/CMakeLists.txt has `if(NOT TARGET apprentice_learner_pofd)
# add_subdirectory(pofd) endif()`: builds the on-policy learners (learner/pofd) from here.
if(NOT TARGET apprentice_learner_pofd AND EXISTS ${PROJECT_SOURCE_DIR}/learner/pofd/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/learner/pofd ${CMAKE_BINARY_DIR}/learner_pofd)
endif()
