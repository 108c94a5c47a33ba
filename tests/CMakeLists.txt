include(GoogleTest)

add_library(digihead_test_support STATIC support/test_support.cpp)
target_include_directories(digihead_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(digihead_test_support PUBLIC digihead_drive GTest::gtest PRIVATE digihead_warnings)

# The second-camera copy of a drive as a command (not a test: for measuring on drives outside the repository).
add_executable(digihead_second_camera_copy tools/second_camera_copy.cpp)
target_link_libraries(digihead_second_camera_copy PRIVATE digihead_test_support digihead_warnings)

# The core's tests: one executable per stage, digihead_<stage>_tests, from the
# files of tests/core/<stage>/ and linked with that stage's library alone (and
# the stages it links), so a stage's tests build and run without the stages
# above it. LINK names further stages (tests/core/reliability uses several).
# Tests of the CLI (they start digihead-cli) sit beside the stage they check;
# every core test executable may run it. `digihead_core_tests` builds them all.
add_custom_target(digihead_core_tests)
function(digihead_stage_tests name)
  cmake_parse_arguments(PARSE_ARGV 1 TESTS "" "" "LINK")
  set(target digihead_${name}_tests)
  add_executable(${target} ${TESTS_UNPARSED_ARGUMENTS})
  if(TARGET digihead_${name})
    target_link_libraries(${target} PRIVATE digihead_${name})
  endif()
  target_link_libraries(${target} PRIVATE ${TESTS_LINK} digihead_test_support GTest::gtest_main digihead_warnings)
  target_compile_definitions(${target} PRIVATE DIGIHEAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DIGIHEAD_CLI="$<TARGET_FILE:digihead-cli>")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_dependencies(${target} digihead-cli)
  add_dependencies(digihead_core_tests ${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endfunction()
add_subdirectory(core/common)
add_subdirectory(core/drive)
add_subdirectory(core/interop)
add_subdirectory(core/movement)
add_subdirectory(core/synth)
add_subdirectory(core/accel)
add_subdirectory(core/pgrid)
add_subdirectory(core/record)
add_subdirectory(core/annotate)
add_subdirectory(core/eval)
add_subdirectory(core/bench)
add_subdirectory(core/appearance)
add_subdirectory(core/reliability)
add_subdirectory(layering)

# The sanitizer subset CI runs (scripts/sanitize.sh --ci-subset): the loaders
# and writers that read what users hand in — drive.json, frames, CSV, masks,
# grid and model files, failing outputs, other tools' label files (COCO RLE,
# palette PNGs through libpng, labelmaps, mapping files) — without the CLI and the slow
# learners, so an ASan + UBSan build of it fits CI's budget (docs/reliability.md).
option(DIGIHEAD_SANITIZER_SUBSET "Also build digihead_loader_tests (the CI sanitizer subset)" OFF)
if(DIGIHEAD_SANITIZER_SUBSET)
  add_executable(digihead_loader_tests
    core/drive/accel_stream_test.cpp core/drive/annotation_store_test.cpp core/drive/atomic_file_test.cpp
    core/drive/csv_table_test.cpp core/drive/drive_test.cpp core/drive/frame_cache_test.cpp
    core/drive/frame_source_test.cpp
    core/reliability/bad_files_test.cpp core/reliability/bad_frames_test.cpp core/reliability/output_failure_test.cpp
    core/pgrid/pgrid_set_test.cpp core/pgrid/probability_grid_test.cpp
    core/appearance/appearance_model_test.cpp
    core/interop/coco_rle_test.cpp core/interop/palette_png_test.cpp core/interop/label_classes_test.cpp
    core/interop/label_round_trip_test.cpp)
  # Only the stages these files use (not eval, annotate, synth, record, bench):
  # half of core's code, so the sanitizer build stays short.
  target_link_libraries(digihead_loader_tests PRIVATE digihead_appearance digihead_interop digihead_accel
    digihead_test_support GTest::gtest_main digihead_warnings)
  target_compile_definitions(digihead_loader_tests PRIVATE DIGIHEAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(DIGIHEAD_BUILD_GUI)
  add_executable(digihead_widgets_tests
    widgets/widgets_test_main.cpp
    widgets/widget_test_support.h
    widgets/main_window_test.cpp
    widgets/drive_session_test.cpp
    widgets/movement_pane_test.cpp
    widgets/crayon_canvas_test.cpp
    widgets/crayon_pane_test.cpp
    widgets/accel_pane_test.cpp
    widgets/job_runner_test.cpp
    widgets/workbench_settings_test.cpp
    widgets/frame_loading_test.cpp
    widgets/evaluate_pane_test.cpp
    widgets/grids_pane_test.cpp
    widgets/workbench_guidance_test.cpp
    widgets/record_dialog_test.cpp
    widgets/review_loop_test.cpp
    widgets/appearance_assist_test.cpp
    widgets/crash_recovery_test.cpp
    widgets/label_interop_dialog_test.cpp
  )
  target_link_libraries(digihead_widgets_tests PRIVATE digihead_widgets digihead_test_support Qt6::Test GTest::gtest digihead_warnings)
  target_compile_definitions(digihead_widgets_tests PRIVATE DIGIHEAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A workbench that paints and is SIGKILLed by crash_recovery_test.cpp.
  add_executable(digihead_crash_painter widgets/crash_painter.cpp widgets/crash_painter.h)
  target_link_libraries(digihead_crash_painter PRIVATE digihead_widgets Qt6::Test digihead_warnings)
  target_compile_definitions(digihead_widgets_tests PRIVATE DIGIHEAD_CRASH_PAINTER="$<TARGET_FILE:digihead_crash_painter>")
  add_dependencies(digihead_widgets_tests digihead_crash_painter)
  # Tests named Figure_* are measurements (they print, and depend on the
  # machine's load): run them by hand with --gtest_filter='*.Figure_*'.
  gtest_discover_tests(digihead_widgets_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-*.Figure_*"
    PROPERTIES LABELS widgets ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()
