digihead_stage(appearance STAGES pgrid movement drive common SOURCES
  appearance_annotation.cpp
  appearance_model.cpp
  appearance_prior.cpp
  appearance_samples.cpp
  appearance_training.cpp
  block_features.cpp
  block_labels.cpp
  random_forest.cpp
)
