digihead_stage_tests(reliability
  bad_frames_test.cpp
  bad_files_test.cpp
  output_failure_test.cpp
  drive_lock_test.cpp
  cli_reliability_test.cpp
  LINK digihead_accel digihead_pgrid)
