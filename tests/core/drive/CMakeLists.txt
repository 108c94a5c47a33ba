target_sources(digihead_core_tests PRIVATE
  accel_stream_test.cpp
  annotation_store_test.cpp
  atomic_file_test.cpp
  atomic_kill_test.cpp
  camera_geometry_test.cpp
  cli_info_test.cpp
  cli_safe_outputs_test.cpp
  csv_table_test.cpp
  drive_test.cpp
  frame_cache_test.cpp
  frame_file_name_test.cpp
  frame_source_test.cpp
  output_guard_test.cpp
)
