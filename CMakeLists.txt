cmake_minimum_required(VERSION 3.25)
project(rlrepro VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: every number this suite reports (returns, speeds) is meant for optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(RLREPRO_NATIVE "Compile with -march=native (without AVX-512 outside the GEMM kernel; see below)" ON)
option(RLREPRO_WERROR "Treat warnings as errors" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian's mujocoConfig.cmake points at a qhull include folder the package does not ship, so the
# library is found directly instead.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(rlrepro_mujoco INTERFACE)
target_link_libraries(rlrepro_mujoco INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(rlrepro_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # .npz result files (core/npz.hpp)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_package(Threads REQUIRED)

# Flags every target of the project shares; recorded verbatim in build info (provenance).
add_library(rlrepro_flags INTERFACE)
target_compile_options(rlrepro_flags INTERFACE -Wall -Wextra)
# GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics (the _mm512_undefined_*
# idiom; GCC bug 105593, fixed in GCC 13) wherever Eigen vectorises with -march=native.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(rlrepro_flags INTERFACE -Wno-maybe-uninitialized)
endif()
if(RLREPRO_WERROR)
  target_compile_options(rlrepro_flags INTERFACE -Werror)
endif()
if(RLREPRO_NATIVE)
  target_compile_options(rlrepro_flags INTERFACE -march=native)
  # On an AVX-512 machine everything but the layers' GEMM kernel (impl/nn/CMakeLists.txt) is built
  # without AVX-512: Eigen's vectorised reductions then use 8 lanes, as on an AVX2-only machine, and
  # the GEMM's 32x12 zmm tile gives the bits of its AVX2 tile (nn/gemm.cpp). So an AVX-512 machine
  # computes the curves of an AVX2 build instead of its own (with AVX-512 Eigen, the DQN CartPole
  # learning test's seed 2 never passed 160, where AVX2 machines reach 500), and the run archives
  # made on AVX2 machines stay what such a build computes.
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-march=native")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512F\n#endif\nint main() { return 0; }"
                            RLREPRO_NATIVE_HAS_AVX512F)
  unset(CMAKE_REQUIRED_FLAGS)
  if(RLREPRO_NATIVE_HAS_AVX512F)
    target_compile_options(rlrepro_flags INTERFACE -mno-avx512f)
  endif()
endif()
# Eigen's GEMM packs its blocks in a stack buffer up to this size and on the heap above it;
# 256x256 float blocks need about 256 KiB each, so raise the limit to keep updates allocation-free.
target_compile_definitions(rlrepro_flags INTERFACE EIGEN_STACK_ALLOCATION_LIMIT=1048576)
target_link_libraries(rlrepro_flags INTERFACE Eigen3::Eigen)
target_include_directories(rlrepro_flags INTERFACE ${CMAKE_SOURCE_DIR}/impl ${CMAKE_SOURCE_DIR})

include(cmake/Modules.cmake)
include(cmake/BuildInfo.cmake)

enable_testing()
include(GoogleTest)

add_subdirectory(impl)
add_subdirectory(checks)
add_subdirectory(apps)
add_subdirectory(tests)
