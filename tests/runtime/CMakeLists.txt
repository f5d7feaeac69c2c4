apprentice_test(runtime_test SOURCES runtime_test.cc DEPS apprentice_runtime LABELS unit)

# Its own binary: flushing denormals changes the whole process (OpenBLAS's worker threads too).
apprentice_test(float_environment_test SOURCES float_environment_test.cc
  DEPS apprentice_runtime apprentice_eigen Threads::Threads LABELS unit TIMEOUT 60)
