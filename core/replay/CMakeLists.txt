# The replay data as every process sees it, without DDS: the in-memory mirror of a SampleReply
# (sample_batch.h). The replay server fills it and the learners read it.
add_library(apprentice_replay_data INTERFACE)
target_include_directories(apprentice_replay_data INTERFACE ${PROJECT_SOURCE_DIR})
