target_sources(digihead_core_tests PRIVATE
  appearance_sweep_test.cpp
  cell_count_runs_test.cpp
  region_evaluation_test.cpp
  results_table_test.cpp
  review_curve_test.cpp
  sweep_test.cpp
  sweep_drives_test.cpp
)
