# apprentice_envs: the task suite (MuJoCo tasks, classic control, insertion), sparse wrappers,
# the registry and BatchedEnv. The MJCF files in models/ are compiled in (embedded_models.cc).
file(GLOB APPRENTICE_ENV_MODELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/*.xml)
set(APPRENTICE_ENV_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cc)
add_custom_command(
  OUTPUT ${APPRENTICE_ENV_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DMODEL_DIR=${CMAKE_CURRENT_SOURCE_DIR}/models
          -DOUT=${APPRENTICE_ENV_EMBEDDED} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_models.cmake
  DEPENDS ${APPRENTICE_ENV_MODELS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_models.cmake
  COMMENT "Embedding core/envs/models/*.xml"
  VERBATIM)

# Debian's mujoco::mujoco names /usr/include/libqhull_r/ (from libqhull-dev, which setup.sh
# installs); where that folder is missing, generation fails, so keep only the include paths
# that exist.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing "")
foreach(dir IN LISTS _mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND _mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing}")

apprentice_library(apprentice_envs
  SOURCES
    random.cc
    episodic_env.cc
    mujoco_model.cc
    mujoco_env.cc
    planar_locomotion.cc
    hopper.cc
    walker2d.cc
    half_cheetah.cc
    swimmer.cc
    inverted_pendulum.cc
    inverted_double_pendulum.cc
    reacher.cc
    cart_pole.cc
    mountain_car.cc
    sparse_reward.cc
    insertion.cc
    ant.cc
    humanoid.cc
    pusher.cc
    registry.cc
    batched_env.cc
    ${APPRENTICE_ENV_EMBEDDED}
  DEPS apprentice_common mujoco::mujoco Threads::Threads)
