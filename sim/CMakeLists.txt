# rehearse_sim: the Bullet world built from a RobotModel and the physics-based checks.
file(GLOB_RECURSE REHEARSE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(rehearse_sim STATIC ${REHEARSE_SIM_SOURCES})
rehearse_target_defaults(rehearse_sim)
target_link_libraries(rehearse_sim PUBLIC rehearse_core PkgConfig::BULLET64 PRIVATE assimp::assimp)
target_include_directories(rehearse_sim SYSTEM PUBLIC ${BULLET64_INCLUDE_DIRS})
