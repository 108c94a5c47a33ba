target_sources(digihead_core PRIVATE
  movement_classifier.cpp
  movement_detector.cpp
  vector_composition.cpp
  thesis_point_detector.cpp
  klt_detector.cpp
  detection_file.cpp
  drive_movement_detection.cpp
  annotation_schedule.cpp
)
