target_sources(digihead_core_tests PRIVATE
  bad_frames_test.cpp
  bad_files_test.cpp
  output_failure_test.cpp
  drive_lock_test.cpp
  cli_reliability_test.cpp
)
