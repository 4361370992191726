# One static library per folder of impl/ (impl/core -> rlrepro_core, ...). Sources are globbed so
# that adding a file needs no CMake edit; CONFIGURE_DEPENDS re-globs on every build.
# Dependencies on other rlrepro modules are linked only when that module exists (the tree grows one
# module at a time); external targets are linked as given.
function(rlrepro_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(deps)
  foreach(d ${ARG_DEPS})
    if(d MATCHES "^rlrepro_")
      list(APPEND deps $<TARGET_NAME_IF_EXISTS:${d}>)
    else()
      list(APPEND deps ${d})
    endif()
  endforeach()
  set(ARG_DEPS ${deps})
  set_property(GLOBAL APPEND PROPERTY RLREPRO_MODULES rlrepro_${name})
  if(srcs)
    add_library(rlrepro_${name} STATIC ${srcs})
    target_link_libraries(rlrepro_${name} PUBLIC rlrepro_flags ${ARG_DEPS})
  else()
    # Header-only so far (a module being written).
    add_library(rlrepro_${name} INTERFACE)
    target_link_libraries(rlrepro_${name} INTERFACE rlrepro_flags ${ARG_DEPS})
  endif()
endfunction()

# One GoogleTest binary per folder of tests/ (tests/nn -> test_nn). LABELS lets ctest select
# groups: `unit` runs in seconds, `learning` trains agents for up to a couple of minutes.
function(rlrepro_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(test_${name} ${srcs})
  target_link_libraries(test_${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(test_${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
               # One value per property: a ';' inside would split into separate properties.
               ENVIRONMENT "RLREPRO_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
               ENVIRONMENT_MODIFICATION "RLREPRO_BINARY=set:${CMAKE_BINARY_DIR}/bin/rlrepro"
    DISCOVERY_TIMEOUT 60)
endfunction()

# Every subfolder that has a CMakeLists.txt takes part; a module in progress adds one when it compiles.
function(rlrepro_add_subdirs)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
