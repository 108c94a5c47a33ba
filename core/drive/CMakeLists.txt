digihead_stage(drive STAGES common SOURCES
  accel_stream.cpp
  annotation_store.cpp
  atomic_file.cpp
  csv_table.cpp
  drive.cpp
  json_file.cpp
  drive_lock.cpp
  drive_summary.cpp
  frame_cache.cpp
  frame_file_name.cpp
  frame_source.cpp
  number_format.cpp
  output_guard.cpp
  camera_geometry.cpp
  png_header.cpp
  unreadable_frames.cpp
)
