# Physics (Bullet), rendering (OSMesa) and campaigns. Filled in by the physics issues.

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
