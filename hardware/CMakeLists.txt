# rehearse_hardware: serial and UDP drivers, device protocols and emulators.
file(GLOB_RECURSE REHEARSE_HARDWARE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rehearse_hardware STATIC ${REHEARSE_HARDWARE_SOURCES})
rehearse_target_defaults(rehearse_hardware)
target_link_libraries(rehearse_hardware PUBLIC rehearse_core Threads::Threads)
