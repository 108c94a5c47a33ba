digihead_stage_tests(accel
  tids_test.cpp
  accel_features_test.cpp
  accel_learners_test.cpp
  movement_fusion_test.cpp
  cli_train_accel_test.cpp
)
