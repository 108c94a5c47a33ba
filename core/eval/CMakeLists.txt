target_sources(digihead_core PRIVATE
  movement_evaluation.cpp
  region_evaluation.cpp
  sweep.cpp
)
