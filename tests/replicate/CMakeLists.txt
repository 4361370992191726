rlrepro_gtest(replicate LIBS rlrepro_replicate LABELS unit)
# The end-to-end smoke replication runs the rlrepro binary, so it is its own binary and label.
add_subdirectory(e2e)
