rlrepro_gtest(ppo LIBS rlrepro_algos rlrepro_train rlrepro_envs)
# The allocation count needs a binary of its own (it replaces the C allocator).
add_subdirectory(noalloc)
