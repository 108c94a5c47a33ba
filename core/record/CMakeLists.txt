digihead_stage(record STAGES drive common SOURCES
  accel_line.cpp
  accel_port.cpp
  csv_appender.cpp
  drive_importer.cpp
  drive_recorder.cpp
  frame_writer.cpp
  lateral_axis.cpp
  sample_frame_assigner.cpp
  sensor_log.cpp
)
