# Off-screen rendering: the OSMesa renderer (never libGL: docs/libraries.md §OSMesa; PNGs via gripsim_io)
# and the snapshots of a trial's moments fed to it.
add_library(gripsim_render
  src/renderer.cpp
  src/snapshot.cpp
)
target_include_directories(gripsim_render PUBLIC include)
target_link_libraries(gripsim_render PUBLIC gripsim_physics gripsim_io gripsim_core
  PRIVATE PkgConfig::OSMESA opencv::core opencv::imgproc)  # imgproc: the contact sheets
