target_sources(digihead_core PRIVATE
  error.cpp
)
