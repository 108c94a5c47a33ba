digihead_stage_tests(common
  cross_validation_test.cpp
  frame_range_test.cpp
  parallel_items_test.cpp
)
