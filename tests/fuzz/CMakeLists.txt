# libFuzzer targets for the loaders (docs/reliability.md). Opt-in with
# -DDIGIHEAD_BUILD_FUZZERS=ON and Clang; the loaders are compiled here once
# more with the fuzzer's coverage instrumentation and ASan + UBSan, so the
# rest of the build is untouched.
set(DIGIHEAD_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
set(core ${PROJECT_SOURCE_DIR}/core)
add_library(digihead_fuzz_loaders STATIC
  ${core}/common/error.cpp
  ${core}/drive/accel_stream.cpp
  ${core}/drive/annotation_store.cpp
  ${core}/drive/atomic_file.cpp
  ${core}/drive/csv_table.cpp
  ${core}/drive/drive.cpp
  ${core}/drive/frame_source.cpp
  ${core}/drive/number_format.cpp
  ${core}/drive/png_header.cpp
  ${core}/movement/movement_classifier.cpp
  ${core}/pgrid/pgrid_set.cpp
  ${core}/pgrid/probability_grid.cpp
  ${core}/accel/accel_model.cpp
  ${core}/accel/accel_features.cpp
  ${core}/accel/accel_feature_stream.cpp
  ${core}/accel/accel_samples.cpp
  ${core}/accel/decision_tree_model.cpp
  ${core}/accel/least_squares_model.cpp
  ${core}/accel/tids.cpp
  ${core}/eval/movement_evaluation.cpp
)
target_include_directories(digihead_fuzz_loaders PUBLIC ${core})
target_compile_options(digihead_fuzz_loaders PUBLIC ${DIGIHEAD_FUZZ_FLAGS})
target_link_libraries(digihead_fuzz_loaders PUBLIC ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json
  TBB::tbb Threads::Threads PRIVATE digihead_warnings)

foreach(name csv drive_json mask pgrids accel_model)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE digihead_fuzz_loaders digihead_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
