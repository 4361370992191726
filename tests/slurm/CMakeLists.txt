# The Slurm executor's pieces that need no cluster (script, parsers, records, preflight errors).
rlrepro_gtest(slurm LIBS rlrepro_replicate LABELS unit)
# Against a real single-node Slurm that tests/slurm/start_slurm.sh starts (label integration).
add_subdirectory(cluster)
