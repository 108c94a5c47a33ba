# Micro-benchmarks (Google Benchmark); built only with -DDIGIHEAD_BUILD_BENCHMARKS=ON.
find_package(benchmark REQUIRED)

add_executable(digihead_accel_benchmark accel_features_benchmark.cpp)
target_link_libraries(digihead_accel_benchmark PRIVATE digihead_core benchmark::benchmark digihead_warnings)

add_executable(digihead_kernels_benchmark kernels_benchmark.cpp)
target_link_libraries(digihead_kernels_benchmark PRIVATE digihead_core benchmark::benchmark digihead_warnings)

# Not Google Benchmark: the movement detectors beside two plain OpenCV
# pipelines on the same frames, scored by the same code (docs/movement.md).
add_executable(digihead_movement_baselines movement_baselines.cpp)
target_link_libraries(digihead_movement_baselines PRIVATE digihead_core CLI11::CLI11 digihead_warnings)

# Not Google Benchmark: export speed and peak memory for N and 4N frames (docs/formats.md).
add_executable(digihead_interop_export interop_export.cpp)
target_link_libraries(digihead_interop_export PRIVATE digihead_core CLI11::CLI11 digihead_warnings)
