cmake_minimum_required(VERSION 3.25)
project(rehearse VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable (the CLI, tests, benchmarks) lands in <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(REHEARSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REHEARSE_BUILD_TESTS "Build the tests" ON)
option(REHEARSE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

if(REHEARSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(console_bridge REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)
# Double-precision Bullet (adds -DBT_USE_DOUBLE_PRECISION); never mix with float headers.
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)

# Warnings as errors on our own targets only; third-party includes come in as SYSTEM.
set(REHEARSE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
# GCC 12 reports false -Wrestrict positives inside std::string at -O2/-O3 (GCC bug 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND REHEARSE_WARNINGS -Wno-restrict)
endif()
# With -fsanitize=address GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex,
# std::function); the Release build keeps the warning.
if(REHEARSE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND REHEARSE_WARNINGS -Wno-maybe-uninitialized)
endif()
function(rehearse_target_defaults target)
  target_compile_options(${target} PRIVATE ${REHEARSE_WARNINGS})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# Where the bundled assets live (used for defaults such as the built-in robot).
set(REHEARSE_ASSET_DIR "${PROJECT_SOURCE_DIR}/assets")

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(hardware)
add_subdirectory(apps)

if(REHEARSE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
