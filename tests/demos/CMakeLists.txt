apprentice_test(demos_dataset_test SOURCES dataset_test.cc DEPS apprentice_demos LABELS unit)
apprentice_test(demos_hdf5_test SOURCES hdf5_test.cc DEPS apprentice_demos LABELS unit)
