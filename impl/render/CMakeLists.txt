rlrepro_module(render DEPS rlrepro_core rlrepro_mujoco ${OSMESA_LIBRARY})
