# The one binary. Each subcommand lives in its own cmd_*.cpp and registers itself (command_registry),
# so adding a subcommand touches no shared file. Linked from object files, so nothing is dropped.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rlrepro ${app_srcs})
get_property(_modules GLOBAL PROPERTY RLREPRO_MODULES)
if(TARGET rlrepro_checks)
  list(APPEND _modules rlrepro_checks)
endif()
target_link_libraries(rlrepro PRIVATE ${_modules} CLI11::CLI11)
set_target_properties(rlrepro PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
