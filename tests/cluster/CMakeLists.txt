# Whole-cluster tests that drive the real processes.
add_test(NAME multihost_netns_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_netns_test.sh ${PROJECT_BINARY_DIR}/bin)
# Whole clusters (three hosts' worth of processes here) with timing-sensitive checks: each runs
# alone, as fault_test and the others marked RUN_SERIAL do.
set_tests_properties(multihost_netns_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS integration
  RUN_SERIAL TRUE)
add_test(NAME reproduce_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(reproduce_test PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME launcher_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launcher_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(launcher_test PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME process_cli_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/process_cli_test.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(process_cli_test PROPERTIES TIMEOUT 120 LABELS integration
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME config_plan_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config_plan_test.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(config_plan_test PROPERTIES TIMEOUT 300 LABELS integration
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME reproducible_run_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproducible_run_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(reproducible_run_test PROPERTIES TIMEOUT 400 LABELS integration
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME fault_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(fault_test PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME sharding_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sharding_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sharding_test PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME launcher_secure_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launcher_secure_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(launcher_secure_test PROPERTIES TIMEOUT 120 LABELS integration
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")

# A hostile participant joins a plain run, then a secure one (hostile_test.sh): forged and
# malformed samples of every kind are rejected and counted, or limited to their documented effect.
apprentice_executable(hostile_peer SOURCES hostile_peer.cc DEPS apprentice_dds)
add_test(NAME hostile_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh plain ${PROJECT_SOURCE_DIR})
set_tests_properties(hostile_test PROPERTIES TIMEOUT 150 LABELS integration RUN_SERIAL TRUE
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME hostile_secure_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh secure ${PROJECT_SOURCE_DIR})
set_tests_properties(hostile_secure_test PROPERTIES TIMEOUT 150 LABELS integration RUN_SERIAL TRUE
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
