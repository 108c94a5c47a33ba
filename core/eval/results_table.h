#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "eval/sweep.h"

namespace digihead {

/// One row group of a results table: grids built from `train`, scored on `test`.
struct ResultsTest {
  std::string label;  ///< e.g. "mountain_up - mountain_down"
  std::vector<SweepTrainDrive> train;
  std::vector<SweepTestDrive> test;
};

/// A (sub-sample rate, threshold) column of the table.
struct OperatingPoint {
  double subsample = 0.7;
  double threshold = 0.98;
};

struct ResultsTableOptions {
  /// Cell size, ROI, repeats, seed and the grid modes compared (a row per mode).
  /// Its thresholds and subsamples are ignored: the columns decide them.
  SweepOptions sweep;
  std::vector<OperatingPoint> points{{0.7, 0.98}, {0.7, 0.9}, {0.4, 0.98}};  ///< Figure 55's columns
};

struct ResultsRow {
  std::string label;
  std::string protocol;  ///< "thesis", "honest" (same drive) or "cross"
  GridMode mode = GridMode::Thesis;
  std::size_t trainFrames = 0, testFrames = 0;
  std::vector<SweepPoint> cells;  ///< one per operating point
};

/// The comparison of Figure 55 (thesis 5.3.3): accuracy with completeness
/// beside it, for several train → test pairs at a few operating points, each
/// the mean over the sweep's repeated sub-sample draws.
struct ResultsTable {
  std::vector<OperatingPoint> points;
  std::vector<ResultsRow> rows;
  double seconds = 0;

  /// Rows × "accuracy (completeness)" columns, as text; n/a where a draw left
  /// no frame out for the honest protocol.
  std::string toText() const;
  /// {"points": [{"subsample", "threshold"}], "rows": [{"test", "protocol", "mode",
  ///  "train_frames", "test_frames", "cells": [{"accuracy", "accuracy_std", "completeness",
  ///  "completeness_std"}]}]} — fractions 0–1, null for n/a (docs/pgrid.md).
  nlohmann::json toJson() const;
};

/// Runs the sweep of each test at the table's operating points. A test whose
/// train and test frames overlap (the same drive) gets a thesis and an honest
/// row per mode; any other a "cross" row.
/// @throws InputError for a bad mask, JobCancelled
ResultsTable buildResultsTable(const std::vector<ResultsTest>& tests, const ResultsTableOptions& options,
                               const JobControl& job = {});

}  // namespace digihead
