# The `rehearse` command line: argument parsing and wiring only.
file(GLOB REHEARSE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(rehearse ${REHEARSE_APP_SOURCES})
rehearse_target_defaults(rehearse)
target_link_libraries(rehearse PRIVATE rehearse_core rehearse_sim rehearse_hardware
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
