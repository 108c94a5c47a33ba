target_sources(digihead_core PRIVATE
  movement_evaluation.cpp
  region_evaluation.cpp
  results_table.cpp
  sweep.cpp
  sweep_drives.cpp
)
