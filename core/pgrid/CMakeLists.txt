target_sources(digihead_core PRIVATE
  frame_classes.cpp
  frame_subsample.cpp
  grid_training.cpp
  class_source.cpp
  drive_annotation.cpp
  pgrid_set.cpp
  grid_comparison.cpp
  probability_grid.cpp
)
