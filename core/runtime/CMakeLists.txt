# What every process main shares: common options, control commands, the run config topic, rates.
#
# The version of a build: the project version, and the git commit with its dirty flag, which
# cmake/GitInfo.cmake writes into a generated header at every build (rewritten only when it
# changes, so a new commit recompiles version.cc alone and relinks the binaries, with no
# reconfigure).
set(apprentice_git_info_header ${PROJECT_BINARY_DIR}/generated/apprentice/git_info.h)
find_package(Git QUIET)
add_custom_target(apprentice_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${apprentice_git_info_header}
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/GitInfo.cmake
  BYPRODUCTS ${apprentice_git_info_header}
  VERBATIM)
apprentice_library(apprentice_version SOURCES version.cc)
add_dependencies(apprentice_version apprentice_git_info)
target_include_directories(apprentice_version PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(apprentice_version PRIVATE
  APPRENTICE_VERSION="${PROJECT_VERSION}" APPRENTICE_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  APPRENTICE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  APPRENTICE_MARCH_FLAG="${APPRENTICE_MARCH}")

# The float environment (flush denormals) is its own library so that benchmarks and tests that
# need nothing else of the runtime can set it too.
apprentice_library(apprentice_float_environment SOURCES float_environment.cc DEPS ${CMAKE_DL_LIBS})
apprentice_library(apprentice_runtime
  SOURCES process_options.cc process_main.cc config_check.cc resume.cc control_listener.cc run_config_channel.cc
  DEPS apprentice_float_environment apprentice_dds apprentice_common apprentice_version CLI11::CLI11)

# provenance.json of a launch (apprentice-ctl provenance): build, host, BLAS, library versions.
list(GET BLAS_LIBRARIES 0 apprentice_blas_library)
apprentice_library(apprentice_provenance SOURCES provenance.cc
  DEPS apprentice_version apprentice_common nlohmann_json::nlohmann_json mujoco::mujoco
       CycloneDDS::ddsc Eigen3::Eigen opencv_core HDF5::HDF5 ${BLAS_LIBRARIES} ${CMAKE_DL_LIBS})
target_compile_definitions(apprentice_provenance PRIVATE
  APPRENTICE_BLAS_LIBRARY="${apprentice_blas_library}" APPRENTICE_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
target_include_directories(apprentice_provenance SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
