target_sources(digihead_core_tests PRIVATE
  parallel_items_test.cpp
)
