rlrepro_gtest(envs_small LIBS rlrepro_envs LABELS unit)
# The CLI test runs the built binary: ctest passes its path in RLREPRO_BINARY; this fallback lets
# the test binary be run by hand as well.
add_dependencies(test_envs_small rlrepro)
target_compile_definitions(test_envs_small PRIVATE RLREPRO_BINARY_FALLBACK="$<TARGET_FILE:rlrepro>")
