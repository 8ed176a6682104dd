# rehearse_core: robot model, kinematics, trajectories, kinematic safety checks.
# Never links sim/, hardware/ or apps/.
file(GLOB_RECURSE REHEARSE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(rehearse_core STATIC ${REHEARSE_CORE_SOURCES})
rehearse_target_defaults(rehearse_core)
target_link_libraries(rehearse_core
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 console_bridge::console_bridge yaml-cpp
          nlohmann_json::nlohmann_json Ceres::ceres)
# Third-party headers are SYSTEM so their warnings do not fail our -Werror build.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(rehearse_core SYSTEM PUBLIC ${_eigen_inc})
target_compile_definitions(rehearse_core PUBLIC REHEARSE_ASSET_DIR="${REHEARSE_ASSET_DIR}")
