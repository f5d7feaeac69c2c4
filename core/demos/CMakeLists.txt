# Demonstration datasets in the D4RL HDF5 layout.
apprentice_library(apprentice_demos
  SOURCES dataset.cc hdf5_util.cc writer.cc reader.cc
  DEPS apprentice_common HDF5::HDF5)
