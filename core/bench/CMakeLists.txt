target_sources(digihead_core PRIVATE
  peak_memory.cpp
  pipeline_benchmark.cpp
)
