# The replay data as every process sees it, without DDS: the step flags and the view of a
# trajectory chunk (TrajectoryChunk's mirror) that actors' data arrives in, the one chunk
# validation, and the in-memory mirror of a SampleReply (sample_batch.h). The DDS layer, the
# replay server and the learners use them.
apprentice_library(apprentice_replay_data SOURCES chunk_validation.cc DEPS)
# Replay shards: names, partitions and the learner's split of a batch across shards.
apprentice_library(apprentice_replay_shards SOURCES shards.cc DEPS apprentice_replay_data apprentice_common)
