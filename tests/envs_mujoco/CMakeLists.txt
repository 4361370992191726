rlrepro_gtest(envs_mujoco LIBS rlrepro_envs rlrepro_render LABELS unit TIMEOUT 120)
