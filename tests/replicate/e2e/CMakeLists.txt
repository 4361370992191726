rlrepro_gtest(replicate_e2e LIBS rlrepro_replicate LABELS integration TIMEOUT 600)
add_dependencies(test_replicate_e2e rlrepro)
# The papers are listed when the tests are discovered, before ctest's environment applies.
target_compile_definitions(test_replicate_e2e PRIVATE RLREPRO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
