# One physics trial: the hand from its URDF, the extruded object, the Bullet scene (and the
# MuJoCo adapter, mujoco/), the trial protocol and its measures.
add_library(gripsim_physics
  src/hand_model.cpp
  src/object_body.cpp
  src/physics_settings.cpp
  src/scene.cpp
  src/trial.cpp
  src/trial_fields.cpp
  src/trial_frontend.cpp
  mujoco/mujoco_engine.cpp
)
target_include_directories(gripsim_physics PUBLIC include)
target_link_libraries(gripsim_physics PUBLIC gripsim_core PkgConfig::BULLET nlohmann_json::nlohmann_json
  PRIVATE gripsim_io PkgConfig::URDFDOM PkgConfig::ASSIMP ${MUJOCO_LIBRARY})
target_include_directories(gripsim_physics SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
# The hand description of this source tree (models/barrett), used when no URDF is given.
target_compile_definitions(gripsim_physics PRIVATE GRIPSIM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
