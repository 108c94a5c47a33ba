target_sources(digihead_core_tests PRIVATE
  pipeline_benchmark_test.cpp
)
