# The selection core: Eigen only, no file formats, no physics, no graphics.
add_library(gripsim_core
  src/contour.cpp
  src/regions.cpp
  src/grasp.cpp
  src/barrett.cpp
  src/configuration.cpp
  src/criteria.cpp
  src/ranking.cpp
)
target_include_directories(gripsim_core PUBLIC include)
target_link_libraries(gripsim_core PUBLIC Eigen3::Eigen)
