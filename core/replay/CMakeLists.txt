# The replay data as every process sees it, without DDS: the step flags and the view of a
# trajectory chunk (TrajectoryChunk's mirror) that actors' data arrives in, and the in-memory
# mirror of a SampleReply (sample_batch.h). The replay server and the learners use them.
add_library(apprentice_replay_data INTERFACE)
target_include_directories(apprentice_replay_data INTERFACE ${PROJECT_SOURCE_DIR})
