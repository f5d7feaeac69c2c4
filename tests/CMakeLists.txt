# One folder of tests per area; each folder's CMakeLists adds its gtest binaries.
foreach(area common dds runtime policy tools envs nets demos shaping replay actor learner pofd discriminator cluster bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
