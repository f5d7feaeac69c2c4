apprentice_test(config_test SOURCES config_test.cc DEPS apprentice_common LABELS unit)
