target_sources(digihead_core_tests PRIVATE
  cross_validation_test.cpp
  frame_range_test.cpp
  parallel_items_test.cpp
)
