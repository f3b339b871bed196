# The selection core: Eigen only, no file formats, no physics, no graphics.
add_library(gripsim_core
  src/contour.cpp
  src/polygon.cpp
  src/format.cpp
  src/proportion.cpp
  src/regions.cpp
  src/grasp.cpp
  src/barrett.cpp
  src/configuration.cpp
  src/criteria.cpp
  src/ranking.cpp
  src/ranking_tables.cpp
  src/learned_weights.cpp
  src/analysis_correlation.cpp
  src/analysis_parameters.cpp
  src/analysis_stability.cpp
  src/analysis_clustering.cpp
)
target_include_directories(gripsim_core PUBLIC include)
target_link_libraries(gripsim_core PUBLIC Eigen3::Eigen)

# The Ferrari-Canny epsilon baseline needs qhull's convex hulls, so it is a library of its
# own beside the core (same layer, one more dependency) rather than inside gripsim_core.
pkg_check_modules(QHULL REQUIRED IMPORTED_TARGET qhull_r)
add_library(gripsim_quality src/epsilon.cpp)
target_link_libraries(gripsim_quality PUBLIC gripsim_core PRIVATE PkgConfig::QHULL)
