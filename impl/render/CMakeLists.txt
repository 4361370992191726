rlrepro_module(render DEPS rlrepro_core rlrepro_mujoco ${CMAKE_DL_LIBS})
# OSMesa is opened when the first frame is drawn (mujoco_renderer.cpp says why), so it is not
# linked; its configure-time path is the loader's second choice.
target_compile_definitions(rlrepro_render PRIVATE RLREPRO_OSMESA_LIBRARY="${OSMESA_LIBRARY}")
