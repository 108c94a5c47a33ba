digihead_stage_tests(record
  accel_line_test.cpp
  cli_import_test.cpp
  recorder_test.cpp
  sample_frame_assigner_test.cpp
  sensor_log_test.cpp
)
