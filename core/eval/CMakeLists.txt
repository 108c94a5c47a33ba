digihead_stage(eval STAGES annotate appearance pgrid movement drive common SOURCES
  appearance_evaluation.cpp
  appearance_sweep.cpp
  cell_count_runs.cpp
  grid_training.cpp
  region_evaluation.cpp
  results_table.cpp
  review_curve.cpp
  sweep.cpp
  sweep_drives.cpp
)
