cmake_minimum_required(VERSION 3.25)
project(DigiHeadWorkbench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DIGIHEAD_WERROR "Treat compiler warnings as errors" OFF)
option(DIGIHEAD_BUILD_GUI "Build the Qt workbench and its tests" ON)
option(DIGIHEAD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DIGIHEAD_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks (benchmarks/)" OFF)
option(DIGIHEAD_BUILD_FUZZERS "Build the libFuzzer targets of the loaders (tests/fuzz/; Clang only)" OFF)

# Warnings live on an INTERFACE target so third-party code is not affected.
add_library(digihead_warnings INTERFACE)
target_compile_options(digihead_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
# GCC 12 reports false -Wrestrict/-Wstringop-overflow positives inside libstdc++'s
# std::string operator+ at -O3 (GCC bug 105329); they are not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(digihead_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow)
endif()
if(DIGIHEAD_WERROR)
  target_compile_options(digihead_warnings INTERFACE -Werror)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio features2d video ml)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)

add_subdirectory(core)

if(DIGIHEAD_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Concurrent Test Charts Svg)
  qt_standard_project_setup()
  add_subdirectory(widgets)
endif()

add_subdirectory(app)

if(DIGIHEAD_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(DIGIHEAD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DIGIHEAD_BUILD_FUZZERS needs Clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_subdirectory(tests/fuzz)
endif()

if(DIGIHEAD_BUILD_TESTS)
  include(CTest)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
