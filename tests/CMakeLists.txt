# One GoogleTest binary per source folder, mirroring the tree; data beside the tests.
set(REHEARSE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party test data (tests skip when absent)")

function(rehearse_add_test_dir dir label)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  if(NOT _sources)
    return()
  endif()
  string(REPLACE "/" "_" _name "${dir}")
  set(_target rehearse_${_name}_test)
  add_executable(${_target} ${_sources})
  rehearse_target_defaults(${_target})
  target_link_libraries(${_target} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${_target} PRIVATE
    REHEARSE_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/${dir}/testdata"
    REHEARSE_SHARED_DATA_DIR="${REHEARSE_SHARED_DATA_DIR}"
    REHEARSE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${_target} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
  set(REHEARSE_LAST_TEST_TARGET ${_target} PARENT_SCOPE)
endfunction()

rehearse_add_test_dir(core/robot unit rehearse_core)
rehearse_add_test_dir(core/trajectory unit rehearse_core)
rehearse_add_test_dir(core/safety unit rehearse_core)
rehearse_add_test_dir(core/motion unit rehearse_core)
rehearse_add_test_dir(sim sim rehearse_sim)
rehearse_add_test_dir(core/backend unit rehearse_core)
rehearse_add_test_dir(hardware hardware rehearse_hardware)
rehearse_add_test_dir(hardware/face_board hardware rehearse_hardware)
rehearse_add_test_dir(hardware/serial hardware rehearse_hardware)
rehearse_add_test_dir(hardware/maestro hardware rehearse_hardware)
rehearse_add_test_dir(hardware/emulators hardware rehearse_hardware)
rehearse_add_test_dir(hardware/joint_controller hardware rehearse_hardware rehearse_sim)
rehearse_add_test_dir(core/face unit rehearse_core)
rehearse_add_test_dir(core/behaviour unit rehearse_core)
rehearse_add_test_dir(sim/render render rehearse_sim)
rehearse_add_test_dir(sim/video render rehearse_sim)
rehearse_add_test_dir(sim/speech render rehearse_sim)
rehearse_add_test_dir(apps unit rehearse_core rehearse_sim nlohmann_json::nlohmann_json)
# The CLI tests run the real binary.
add_dependencies(${REHEARSE_LAST_TEST_TARGET} rehearse)

if(REHEARSE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
