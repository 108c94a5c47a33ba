digihead_stage(movement STAGES drive common SOURCES
  movement_classifier.cpp
  movement_detector.cpp
  vector_composition.cpp
  thesis_point_detector.cpp
  corner_response.cpp
  ground_plane_depth.cpp
  klt_detector.cpp
  detection_file.cpp
  movement_calibration.cpp
  calibrated_drive_movement.cpp
  drive_movement_detection.cpp
  annotation_schedule.cpp
  movement_evaluation.cpp
  horizon_estimation.cpp
)
# sqrt never sees a negative here; without errno to set, the loop vectorises.
set_source_files_properties(corner_response.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
