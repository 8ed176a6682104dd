# rehearse_sim: the Bullet world built from a RobotModel, the physics-based checks, the OSMesa
# renderer (render/), the FFmpeg video writer (video/) and espeak-ng speech (speech/).
file(GLOB_RECURSE REHEARSE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(rehearse_sim STATIC ${REHEARSE_SIM_SOURCES})
rehearse_target_defaults(rehearse_sim)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET
  libavformat libavcodec libswscale libswresample libavutil)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
# OSMesa comes first among the graphics libraries: a libGL ahead of it makes glGetString
# return NULL.
target_link_libraries(rehearse_sim PUBLIC rehearse_core PkgConfig::BULLET64
  PRIVATE PkgConfig::OSMESA assimp::assimp PkgConfig::FFMPEG PkgConfig::ESPEAK_NG Threads::Threads)
target_include_directories(rehearse_sim SYSTEM PUBLIC ${BULLET64_INCLUDE_DIRS})
