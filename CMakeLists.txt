cmake_minimum_required(VERSION 3.22)
project(apprentice VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the learners and the actors are only meaningful when optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Binaries must run on every x86-64 host of a cluster: the default targets plain x86-64. Set
# APPRENTICE_MARCH (e.g. x86-64-v3 for a homogeneous cluster, or "native") to tune for more.
set(APPRENTICE_MARCH "" CACHE STRING "CPU to optimise for (-march=...); empty: the compiler's default")
option(APPRENTICE_BUILD_TESTS "Build the tests" ON)
option(APPRENTICE_BUILD_BENCHMARKS "Build the benchmarks" ON)
# libFuzzer targets (tests/fuzz) with ASan and UBSan: clang only, in a build directory of their
# own (scripts/fuzz.sh configures build-fuzz/), because every library of that tree is
# instrumented. The normal build never sets it.
option(APPRENTICE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; own build dir)" OFF)
if(APPRENTICE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "APPRENTICE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang); see scripts/fuzz.sh")
  endif()
  # Coverage instrumentation and sanitizers everywhere; libFuzzer's main only in the targets.
  # A UBSan report aborts so the fuzzer keeps it as a crash.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)
include(cmake/ApprenticeHelpers.cmake)

add_subdirectory(proto)
add_subdirectory(core)
set(APPRENTICE_PROCESS_FOLDERS actor replay_server discriminator_server learner tools)
foreach(component ${APPRENTICE_PROCESS_FOLDERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
# Process folders depend on core/ and proto/ only: what two processes share belongs in core/.
apprentice_check_process_links(${APPRENTICE_PROCESS_FOLDERS})

if(APPRENTICE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APPRENTICE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
