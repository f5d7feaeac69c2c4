# Warnings and optimisation flags shared by every target of the project.
add_library(apprentice_flags INTERFACE)
target_compile_options(apprentice_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wno-missing-field-initializers>)
if(APPRENTICE_MARCH)
  target_compile_options(apprentice_flags INTERFACE -march=${APPRENTICE_MARCH})
endif()

# apprentice_library(NAME SOURCES ... DEPS ...): a library of the project with its flags.
function(apprentice_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE apprentice_flags)
endfunction()

# apprentice_executable(NAME SOURCES ... DEPS ...): a program, written to build/bin.
function(apprentice_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} apprentice_flags)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# apprentice_test(NAME SOURCES ... DEPS ... [TIMEOUT s] [LABELS ...]): one gtest binary, one ctest
# entry. Tests run with the loopback DDS profile so they never leave 127.0.0.1.
function(apprentice_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main apprentice_flags)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml;APPRENTICE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# apprentice_check_process_links(FOLDER ...): stops the configure when a target defined under one
# process folder links a library target defined under another, so the processes stay
# independent of each other and share code only through core/ and proto/. Tests may link several.
function(_apprentice_folder_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    _apprentice_folder_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

function(apprentice_check_process_links)
  foreach(folder ${ARGN})
    if(EXISTS ${PROJECT_SOURCE_DIR}/${folder}/CMakeLists.txt)
      _apprentice_folder_targets(${PROJECT_SOURCE_DIR}/${folder} targets)
      foreach(target ${targets})
        set(owner_of_${target} ${folder})
      endforeach()
      set(targets_of_${folder} ${targets})
    endif()
  endforeach()
  foreach(folder ${ARGN})
    foreach(target ${targets_of_${folder}})
      get_target_property(links ${target} LINK_LIBRARIES)
      get_target_property(interface_links ${target} INTERFACE_LINK_LIBRARIES)
      foreach(dep ${links} ${interface_links})
        if(DEFINED owner_of_${dep} AND NOT owner_of_${dep} STREQUAL folder)
          message(FATAL_ERROR "${folder}/ target ${target} links ${dep} of ${owner_of_${dep}}/: "
                              "process folders may depend on core/ and proto/ only; move what "
                              "they share into core/")
        endif()
      endforeach()
    endforeach()
  endforeach()
endfunction()
