target_sources(digihead_core_tests PRIVATE
  movement_classifier_test.cpp
)
