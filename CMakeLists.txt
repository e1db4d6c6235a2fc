cmake_minimum_required(VERSION 3.25)
project(mushy VERSION 0.1.0 LANGUAGES C CXX)

# One build for everything; every dependency is a Debian package (scripts/install-deps).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MUSHY_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MUSHY_WERROR "Treat warnings as errors" ON)
option(MUSHY_BENCH "Build the benchmarks in bench/" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O2 (GCC bug
# 105651); they are not in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(MUSHY_WERROR)
  add_compile_options(-Werror)
endif()
if(MUSHY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(CGAL REQUIRED)
# deal.II backs the capsule FEM (a later backend); found here so the build reports it.
find_package(deal.II 9.4 QUIET HINTS /usr/share/cmake/deal.II)
# scripts/build (and so CI) installs deal.II and sets this: a missing deal.II must not silently
# skip the capsule FEM's tests there.
option(MUSHY_REQUIRE_DEALII "Fail the configure step when deal.II is not found" OFF)
if(MUSHY_REQUIRE_DEALII AND NOT deal.II_FOUND)
  message(FATAL_ERROR "deal.II 9.4 not found (Debian package libdeal.ii-dev): the capsule FEM "
                      "backend and its tests need it")
endif()
message(STATUS "CGAL: ${CGAL_FOUND}, deal.II: ${deal.II_FOUND}")

include_directories(${PROJECT_SOURCE_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
include(GoogleTest)
enable_testing()

add_subdirectory(proto)
add_subdirectory(support)
add_subdirectory(fem_service)
add_subdirectory(dem_service)
add_subdirectory(orchestrator)
add_subdirectory(tests)
if(MUSHY_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
