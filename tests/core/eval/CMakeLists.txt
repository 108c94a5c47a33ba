target_sources(digihead_core_tests PRIVATE
  region_evaluation_test.cpp
  sweep_test.cpp
)
