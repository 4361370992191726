rlrepro_module(envs DEPS rlrepro_core rlrepro_mujoco PNG::PNG ${OSMESA_LIBRARY})
