# The appearance classifier (docs/appearance.md). XGBoost (Debian's
# libxgboost-dev, C API) is the boosted learner beside our random forest.
# Found by file, not find_package: Debian's XGBoost config also names the
# /usr/bin/xgboost tool of another package and fails without it.
find_path(XGBOOST_INCLUDE_DIR xgboost/c_api.h REQUIRED)
find_library(XGBOOST_LIBRARY xgboost REQUIRED)
digihead_stage(appearance STAGES pgrid movement drive common SOURCES
  appearance_annotation.cpp
  appearance_calibration.cpp
  appearance_model.cpp
  appearance_prior.cpp
  appearance_samples.cpp
  appearance_training.cpp
  block_features.cpp
  block_labels.cpp
  boosted_trees.cpp
  feature_set.cpp
  random_forest.cpp
)
target_include_directories(digihead_appearance SYSTEM PRIVATE ${XGBOOST_INCLUDE_DIR})
target_link_libraries(digihead_appearance PRIVATE ${XGBOOST_LIBRARY})
