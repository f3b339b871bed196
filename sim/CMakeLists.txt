# sim/: four rooms, each its own library with an include prefix matching its folder, and one
# way between them (sim/README.md): physics <- render, physics <- campaign <- report.
# Sources are listed one by one (no glob).

# Single-precision Bullet (bullet.pc), not bullet-float64: faster per step on a hand-and-object
# scene (docs/libraries.md §Bullet precision), trials are short and everything
# is metre-sized, so float's 1e-7 relative resolution is sub-micron. Every user of the physics
# headers gets the matching BT_USE_DOUBLE_PRECISION setting (none) from the imported target.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)  # simulate --json's object (physics/trial_frontend)
# MuJoCo (libmujoco-dev 2.2.2) by header and library: Debian's mujocoConfig.cmake lists
# /usr/include/libqhull_r/, which exists only with libqhull-dev, and CMake then rejects its target.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)

add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(campaign)
add_subdirectory(report)
