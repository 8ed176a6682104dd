# rehearse_hardware: serial and UDP drivers, device protocols and emulators (issue 5).
# Nothing is built here yet; the target exists so apps/ can already link the folder.
add_library(rehearse_hardware INTERFACE)
target_link_libraries(rehearse_hardware INTERFACE rehearse_core)
