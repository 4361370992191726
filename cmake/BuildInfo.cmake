# Provenance for every result file: the git commit (and whether the tree was dirty) is re-read on
# every build, the compiler and flags at configure time. Both land in the rlrepro_buildinfo library.
set(RLREPRO_GEN_DIR ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${RLREPRO_GEN_DIR})

get_target_property(_flag_opts rlrepro_flags INTERFACE_COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(RLREPRO_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}} ${_flag_opts}")
string(REPLACE ";" " " RLREPRO_CXX_FLAGS "${RLREPRO_CXX_FLAGS}")
string(STRIP "${RLREPRO_CXX_FLAGS}" RLREPRO_CXX_FLAGS)
set(RLREPRO_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
configure_file(${CMAKE_SOURCE_DIR}/cmake/build_config.cpp.in ${RLREPRO_GEN_DIR}/build_config.cpp @ONLY)

add_custom_target(rlrepro_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${RLREPRO_GEN_DIR}/git_info.cpp
          -P ${CMAKE_SOURCE_DIR}/cmake/write_git_info.cmake
  BYPRODUCTS ${RLREPRO_GEN_DIR}/git_info.cpp
  COMMENT "Reading git commit for build provenance")

add_library(rlrepro_buildinfo STATIC ${RLREPRO_GEN_DIR}/build_config.cpp ${RLREPRO_GEN_DIR}/git_info.cpp)
add_dependencies(rlrepro_buildinfo rlrepro_git_info)
target_link_libraries(rlrepro_buildinfo PUBLIC rlrepro_flags)
