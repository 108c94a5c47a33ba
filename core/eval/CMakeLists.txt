digihead_stage(eval STAGES pgrid movement drive common SOURCES
  grid_training.cpp
  region_evaluation.cpp
  results_table.cpp
  sweep.cpp
  sweep_drives.cpp
)
