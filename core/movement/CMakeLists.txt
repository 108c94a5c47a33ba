target_sources(digihead_core PRIVATE
  movement_classifier.cpp
)
