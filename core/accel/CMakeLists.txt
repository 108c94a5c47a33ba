digihead_stage(accel STAGES movement drive common SOURCES
  tids.cpp
  accel_features.cpp
  accel_feature_stream.cpp
  accel_samples.cpp
  least_squares_model.cpp
  decision_tree_model.cpp
  accel_model.cpp
  movement_fusion.cpp
  accel_drive_methods.cpp
)
