# One physics trial: the engine-neutral protocol, measures and outcome (src/), the hand and
# object descriptions every engine builds from, and one adapter per engine (bullet/; mujoco/).
# The grip's wrench space (src/grip_wrench.cpp) solves small LPs with GLPK (libglpk-dev, no
# pkg-config file: by header and library).
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(gripsim_physics
  src/engine.cpp
  src/step_profile.cpp
  src/grip_wrench.cpp
  src/hand_model.cpp
  src/object_model.cpp
  src/field.cpp
  src/physics_settings.cpp
  src/trial.cpp
  src/trial_geometry.cpp
  src/trial_measures.cpp
  src/trial_fields.cpp
  src/trial_frontend.cpp
  src/trial_samples.cpp
  bullet/src/bullet_engine.cpp
  bullet/src/hand_instance.cpp
  bullet/src/object_body.cpp
  bullet/src/scene.cpp
  mujoco/mujoco_engine.cpp
  mujoco/mujoco_mjcf.cpp
  mujoco/mujoco_model.cpp
)
target_include_directories(gripsim_physics PUBLIC include bullet/include)
target_link_libraries(gripsim_physics PUBLIC gripsim_core PkgConfig::BULLET nlohmann_json::nlohmann_json
  PRIVATE gripsim_io PkgConfig::URDFDOM PkgConfig::ASSIMP ${MUJOCO_LIBRARY} ${GLPK_LIBRARY})
target_include_directories(gripsim_physics SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR} ${GLPK_INCLUDE_DIR})
# The hand description of this source tree (models/barrett), used when no URDF is given.
target_compile_definitions(gripsim_physics PRIVATE GRIPSIM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
