target_sources(digihead_core_tests PRIVATE
  appearance_calibration_test.cpp
  appearance_model_test.cpp
  appearance_prediction_test.cpp
  cli_appearance_test.cpp
  block_features_test.cpp
  boosted_trees_test.cpp
  feature_set_test.cpp
)
