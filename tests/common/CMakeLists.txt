apprentice_test(config_test SOURCES config_test.cc DEPS apprentice_common LABELS unit)
apprentice_test(checksummed_file_test SOURCES checksummed_file_test.cc DEPS apprentice_common LABELS unit)
