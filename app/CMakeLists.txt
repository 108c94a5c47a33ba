add_executable(digihead-cli
  cli/main.cpp
  cli/interrupt_guard.cpp
  cli/command_progress.cpp
  cli/output_checks.cpp
  cli/option_lists.cpp
  cli/appearance_forest_options.cpp
  cli/command_info.cpp
  cli/command_train_accel.cpp
  cli/command_calibrate_movement.cpp
  cli/command_build_grids.cpp
  cli/command_annotate.cpp
  cli/command_sweep.cpp
  cli/command_evaluate_grids.cpp
  cli/command_bench.cpp
  cli/command_compare_grids.cpp
  cli/command_synth.cpp
  cli/command_detect.cpp
  cli/command_evaluate_movement.cpp
  cli/command_record.cpp
  cli/command_import.cpp
  cli/command_train_appearance.cpp
  cli/command_evaluate_appearance.cpp
  cli/command_export.cpp
  cli/command_import_labels.cpp
  cli/command_estimate_horizon.cpp
  cli/command_review_curve.cpp
)
target_include_directories(digihead-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(digihead-cli PRIVATE digihead_core CLI11::CLI11 digihead_warnings)
install(TARGETS digihead-cli)

if(DIGIHEAD_BUILD_GUI)
  qt_add_executable(digihead gui/main.cpp)
  target_link_libraries(digihead PRIVATE digihead_widgets digihead_warnings)
  install(TARGETS digihead)
endif()
