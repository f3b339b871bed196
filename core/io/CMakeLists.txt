# Input adapters around the core: contour files, silhouette images (OpenCV), meshes (assimp),
# and the built-in shapes of models/objects embedded into the library at build time.

# Debian ships OpenCV's per-module -dev packages without the CMake package or opencv4.pc,
# so the three modules used are found by hand.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
  add_library(opencv::${m} UNKNOWN IMPORTED GLOBAL)  # GLOBAL: tests draw images too
  set_target_properties(opencv::${m} PROPERTIES IMPORTED_LOCATION ${OPENCV_${m}_LIB}
    INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()
set_property(TARGET opencv::core APPEND PROPERTY INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)

file(GLOB SHAPE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/objects/*.txt)
set(BUILTIN_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_shapes_data.cpp)
# A list's ';' would split the command (or end it, in the shell): pass it '|'-separated.
string(REPLACE ";" "|" SHAPE_FILES_ARG "${SHAPE_FILES}")
add_custom_command(OUTPUT ${BUILTIN_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${BUILTIN_CPP} "-DFILES=${SHAPE_FILES_ARG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shapes.cmake
  DEPENDS ${SHAPE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shapes.cmake
  COMMENT "Embedding built-in shapes" VERBATIM)

add_library(gripsim_io
  src/contour_file.cpp
  src/files.cpp
  src/image.cpp
  src/mesh.cpp
  src/raster.cpp
  src/shape_source.cpp
  src/weights_file.cpp
  ${BUILTIN_CPP}
)
target_include_directories(gripsim_io PUBLIC include)
find_package(nlohmann_json REQUIRED)  # weights.json (weights_file)
target_link_libraries(gripsim_io PUBLIC gripsim_core
  PRIVATE nlohmann_json::nlohmann_json opencv::core opencv::imgproc opencv::imgcodecs PkgConfig::ASSIMP)

# Grip figures (gripsim draw), OpenCV drawing.
target_sources(gripsim_io PRIVATE src/draw.cpp)
