apprentice_library(apprentice_common
  SOURCES error.cc config.cc logging.cc signals.cc checksummed_file.cc persistent_counters.cc
    reject_reason.cc side_thread.cc
  DEPS yaml-cpp spdlog::spdlog fmt::fmt Threads::Threads)
