# Every dependency comes from a Debian package; scripts/setup.sh installs them.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(BLAS REQUIRED)            # OpenBLAS (libopenblas-dev) provides it
find_package(mujoco 2.2 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED) # ddsc and idlc_generate()
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
if(APPRENTICE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(APPRENTICE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Eigen hands its large products to OpenBLAS (EIGEN_USE_BLAS); see core/nets.
add_library(apprentice_eigen INTERFACE)
target_link_libraries(apprentice_eigen INTERFACE Eigen3::Eigen ${BLAS_LIBRARIES})
target_compile_definitions(apprentice_eigen INTERFACE EIGEN_USE_BLAS)
