rlrepro_module(envs DEPS rlrepro_core rlrepro_mujoco rlrepro_render PNG::PNG)

# The MuJoCo models ship inside the binary: every assets/*.xml becomes a byte array in a generated
# source file, regenerated whenever an asset (or the script) changes.
file(GLOB mujoco_xml_assets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/assets/*.xml)
set(mujoco_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/mujoco_assets_generated.cpp)
add_custom_command(
  OUTPUT ${mujoco_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN_DIR=${CMAKE_CURRENT_SOURCE_DIR}/mujoco/assets -DOUT=${mujoco_assets_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/embed_assets.cmake
  DEPENDS ${mujoco_xml_assets} ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/embed_assets.cmake
  COMMENT "Embedding MuJoCo MJCF assets"
  VERBATIM)
target_sources(rlrepro_envs PRIVATE ${mujoco_assets_cpp})
