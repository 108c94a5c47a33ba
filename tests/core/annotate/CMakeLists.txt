digihead_stage_tests(annotate
  cli_annotate_shards_test.cpp
  cross_camera_test.cpp
  drive_annotation_test.cpp
  frame_annotator_test.cpp
  mask_propagation_test.cpp
  review_order_test.cpp
)
