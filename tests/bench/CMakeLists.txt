# Google Benchmark binaries; run by hand (see README.md), never as timed tests.
find_package(benchmark REQUIRED)
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(_src ${_bench_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  rehearse_target_defaults(${_name})
  target_link_libraries(${_name} PRIVATE rehearse_sim rehearse_hardware benchmark::benchmark)
endforeach()
