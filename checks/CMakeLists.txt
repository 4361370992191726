# Analytical checks: each a named function with a closed-form or brute-force answer.
file(GLOB_RECURSE check_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(check_srcs)
  add_library(rlrepro_checks STATIC ${check_srcs})
  # Boost.Math (header-only) gives the chi-square tail of the PER check.
  target_link_libraries(rlrepro_checks PUBLIC rlrepro_flags rlrepro_core nlohmann_json::nlohmann_json Boost::headers)
  # Only the modules the checks use, so a module in progress elsewhere cannot break them.
  foreach(m tabular nn replay algos)
    if(TARGET rlrepro_${m})
      target_link_libraries(rlrepro_checks PUBLIC rlrepro_${m})
    endif()
  endforeach()
endif()
