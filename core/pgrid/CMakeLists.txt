digihead_stage(pgrid STAGES movement drive common SOURCES
  frame_classes.cpp
  frame_subsample.cpp
  class_source.cpp
  pgrid_set.cpp
  grid_comparison.cpp
  probability_grid.cpp
  region_of_interest.cpp
)
