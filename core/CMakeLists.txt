# core/: the shared library of every process, one sub-library per concept.
foreach(part common replay dds runtime plot envs nets demos shaping discriminator policy)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
