target_sources(digihead_core_tests PRIVATE
  appearance_model_test.cpp
  appearance_prediction_test.cpp
  cli_appearance_test.cpp
  block_features_test.cpp
)
