target_sources(digihead_core_tests PRIVATE
  yaw_method_test.cpp
  horizon_estimation_test.cpp
  movement_classifier_test.cpp
  vector_composition_test.cpp
  movement_detector_test.cpp
  corner_response_test.cpp
  ground_plane_depth_test.cpp
  klt_pose_test.cpp
  drive_movement_detection_test.cpp
  annotation_schedule_test.cpp
  movement_evaluation_test.cpp
  cli_movement_test.cpp
  movement_calibration_test.cpp
)
