apprentice_test(runtime_test SOURCES runtime_test.cc DEPS apprentice_runtime LABELS unit)
