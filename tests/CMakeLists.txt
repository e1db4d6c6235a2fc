# One folder per concern; each folder's CMakeLists adds its ctest cases.
foreach(sub support wire results geometry dem fem orchestrator e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
