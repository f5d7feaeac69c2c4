apprentice_test(dds_validation_test SOURCES validation_test.cc DEPS apprentice_dds LABELS unit)
apprentice_test(dds_wrappers_test SOURCES wrappers_test.cc DEPS apprentice_dds LABELS unit)
apprentice_test(dds_fallback_profile_test SOURCES fallback_profile_test.cc DEPS apprentice_dds LABELS unit)
# Unlike the others, this test must start with CYCLONEDDS_URI unset.
set_tests_properties(dds_fallback_profile_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=")

apprentice_executable(dds_peer SOURCES dds_peer.cc DEPS apprentice_dds CLI11::CLI11)
apprentice_test(dds_two_process_test SOURCES dds_two_process_test.cc DEPS apprentice_dds
  LABELS integration TIMEOUT 180)
target_compile_definitions(dds_two_process_test PRIVATE APPRENTICE_DDS_PEER="$<TARGET_FILE:dds_peer>")
add_dependencies(dds_two_process_test dds_peer)

if(APPRENTICE_BUILD_BENCHMARKS)
  apprentice_executable(dds_throughput SOURCES dds_throughput.cc DEPS apprentice_dds CLI11::CLI11)
endif()

# DDS Security: a run's certificates (scripts/make_certs.sh) enforce who may publish and read.
apprentice_executable(security_peer SOURCES security_peer.cc DEPS apprentice_dds)
add_test(NAME dds_security_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(dds_security_test PROPERTIES TIMEOUT 120 LABELS integration
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
