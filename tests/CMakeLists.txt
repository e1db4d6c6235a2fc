# One folder per concern; each folder's CMakeLists adds its ctest cases.
set(MUSHY_TEST_DIRS "support;wire;results;geometry;geometry3d;dem;dem3d;liquid;liquid3d;fem;fem_dealii;orchestrator;e2e;viewer"
    CACHE STRING "Test folders to build (all by default)")
foreach(sub IN LISTS MUSHY_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
