# Physics (Bullet), rendering (OSMesa) and campaigns. Sources are listed one by one (no glob);
# each engineer adds their own files to gripsim_sim.

# Single-precision Bullet (bullet.pc), not bullet-float64: toolchain.md measured it about
# 1.5-2 times faster per step on this hand-and-object scene, trials are short and everything
# is metre-sized, so float's 1e-7 relative resolution is sub-micron. Every user of the sim
# headers gets the matching BT_USE_DOUBLE_PRECISION setting (none) from the imported target.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)

add_library(gripsim_sim
  src/hand_model.cpp
)
target_include_directories(gripsim_sim PUBLIC include)
target_link_libraries(gripsim_sim PUBLIC gripsim_io gripsim_core PkgConfig::BULLET
  PRIVATE PkgConfig::URDFDOM PkgConfig::ASSIMP)
# One physics trial (issue 4): the extruded object, the scene and the protocol.
target_sources(gripsim_sim PRIVATE src/object_body.cpp src/scene.cpp src/trial.cpp)
# The hand description of this source tree (models/barrett), used when no URDF is given.
target_compile_definitions(gripsim_sim PRIVATE GRIPSIM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# Off-screen renderer: OSMesa only (never libGL, toolchain note), no Bullet; PNGs via OpenCV.
# core/io's opencv:: targets are not visible in this sibling directory: same definitions here.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
foreach(m core imgproc imgcodecs)
  if(NOT TARGET opencv::${m})
    add_library(opencv::${m} UNKNOWN IMPORTED)
    set_target_properties(opencv::${m} PROPERTIES IMPORTED_LOCATION ${OPENCV_${m}_LIB}
      INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR} INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
  endif()
endforeach()
add_library(gripsim_render src/renderer.cpp)
target_include_directories(gripsim_render PUBLIC include)
target_link_libraries(gripsim_render PRIVATE PkgConfig::OSMESA opencv::core opencv::imgproc opencv::imgcodecs)
# Snapshots of trial moments and contact sheets (the renderer fed with the hand and object).
target_sources(gripsim_sim PRIVATE src/snapshot.cpp)
target_link_libraries(gripsim_sim PUBLIC gripsim_render PRIVATE opencv::core opencv::imgproc)

# Campaigns (issue 5): campaign files (yaml-cpp), the SQLite store, the threaded runner.
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
target_sources(gripsim_sim PRIVATE src/campaign_file.cpp src/campaign_plan.cpp src/campaign_store.cpp
  src/campaign_runner.cpp)
target_link_libraries(gripsim_sim PRIVATE yaml-cpp SQLite::SQLite3 PUBLIC Threads::Threads)
target_link_libraries(gripsim_sim PRIVATE gripsim_quality)  # Ferrari-Canny epsilon of each trial's grip

# The criterion-versus-success report (issue 7): reads the store with SQLite directly; no
# physics. Its plots come from tools/report_plots.py (matplotlib) run by the report.
add_library(gripsim_report src/report.cpp src/report_stats.cpp src/report_write.cpp)
target_include_directories(gripsim_report PUBLIC include)
target_link_libraries(gripsim_report PUBLIC gripsim_core PRIVATE SQLite::SQLite3)
target_compile_definitions(gripsim_report PRIVATE GRIPSIM_REPORT_PLOTS="${PROJECT_SOURCE_DIR}/tools/report_plots.py")
