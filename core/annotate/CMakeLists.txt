digihead_stage(annotate STAGES appearance pgrid movement drive common SOURCES
  drive_annotation.cpp
  frame_annotator.cpp
  mask_propagation.cpp
  representative_frame.cpp
  review_order.cpp
)
