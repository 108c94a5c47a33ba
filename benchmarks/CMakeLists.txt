# Micro-benchmarks (Google Benchmark); built only with -DDIGIHEAD_BUILD_BENCHMARKS=ON.
find_package(benchmark REQUIRED)

add_executable(digihead_accel_benchmark accel_features_benchmark.cpp)
target_link_libraries(digihead_accel_benchmark PRIVATE digihead_core benchmark::benchmark digihead_warnings)

add_executable(digihead_kernels_benchmark kernels_benchmark.cpp)
target_link_libraries(digihead_kernels_benchmark PRIVATE digihead_core benchmark::benchmark digihead_warnings)
