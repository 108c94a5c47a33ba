#include "eval/results_table.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace digihead {

namespace {

void addUnique(std::vector<double>& v, double x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

std::string percent(double f) {
  if (std::isnan(f)) return "n/a";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100 * f);
  return buf;
}

std::string formatPoint(double v) {
  std::ostringstream o;
  o << v;
  std::string s = o.str();
  // ".7 / .98", as the thesis writes its columns
  if (s.rfind("0.", 0) == 0) s.erase(0, 1);
  return s;
}

// Stage `index` of `count` of a job, its progress scaled into the whole.
JobControl stageOf(const JobControl& job, std::size_t index, std::size_t count) {
  JobControl step;
  step.stop = job.stop;
  if (job.progress)
    step.progress = [&job, index, count](std::size_t done, std::size_t total) {
      constexpr std::size_t kUnits = 1000;
      job.report(index * kUnits + (total ? kUnits * done / total : kUnits), count * kUnits);
    };
  return step;
}

nlohmann::json fraction(double f) { return std::isnan(f) ? nlohmann::json() : nlohmann::json(f); }

}  // namespace

ResultsTable buildResultsTable(const std::vector<ResultsTest>& tests, const ResultsTableOptions& options,
                               const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.points.empty()) throw std::invalid_argument("a results table needs at least one (sub-sample, threshold) point");
  SweepOptions so = options.sweep;
  so.thresholds.clear();
  so.subsamples.clear();
  for (const OperatingPoint& p : options.points) {
    addUnique(so.thresholds, p.threshold);
    addUnique(so.subsamples, p.subsample);
  }
  ResultsTable table;
  table.points = options.points;
  for (std::size_t ti = 0; ti < tests.size(); ++ti) {
    const ResultsTest& test = tests[ti];
    const JobControl step = stageOf(job, ti, tests.size());
    const SweepData data = SweepData::load(test.train, test.test, so, step);
    const SweepResult r = runSweep(data, so, step);
    std::vector<std::string> protocols = r.overlap ? std::vector<std::string>{"thesis", "honest"}
                                                   : std::vector<std::string>{"thesis"};
    for (GridMode mode : so.modes) {
      for (const std::string& protocol : protocols) {
        ResultsRow row;
        row.label = test.label;
        row.protocol = r.overlap ? protocol : "cross";
        row.mode = mode;
        row.trainFrames = r.trainFrames;
        row.testFrames = r.testFrames;
        for (const OperatingPoint& p : options.points) {
          auto it = std::find_if(r.points.begin(), r.points.end(), [&](const SweepPoint& s) {
            return s.mode == mode && s.protocol == protocol && s.subsample == p.subsample && s.threshold == p.threshold;
          });
          if (it == r.points.end()) throw std::logic_error("the sweep lacks a point of the results table");
          row.cells.push_back(*it);
        }
        table.rows.push_back(std::move(row));
      }
    }
  }
  table.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return table;
}

std::string ResultsTable::toText() const {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head{"train - test", "protocol", "mode", "frames"};
  for (const OperatingPoint& p : points)
    head.push_back(formatPoint(p.subsample) + " / " + formatPoint(p.threshold) + "  acc (compl)");
  cells.push_back(head);
  for (const ResultsRow& row : rows) {
    std::vector<std::string> line{row.label, row.protocol, gridModeName(row.mode),
                                  std::to_string(row.trainFrames) + "/" + std::to_string(row.testFrames)};
    for (const SweepPoint& p : row.cells) {
      const bool na = p.accuracy.n == 0 || std::isnan(p.accuracy.mean);
      line.push_back(na ? "n/a" : percent(p.accuracy.mean) + " (" + percent(p.completeness.mean) + ")");
    }
    cells.push_back(line);
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& line : cells)
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  std::ostringstream o;
  for (std::size_t li = 0; li < cells.size(); ++li) {
    for (std::size_t i = 0; i < cells[li].size(); ++i) {
      const std::string& s = cells[li][i];
      o << (i ? "  " : "") << s << std::string(width[i] - s.size(), ' ');
    }
    o << "\n";
    if (li == 0) {
      std::size_t all = 0;
      for (std::size_t w : width) all += w + 2;
      o << std::string(all - 2, '-') << "\n";
    }
  }
  o << "accuracy: share of the classified gold pixels (lower half) classified right; completeness: share of the gold "
       "pixels classified; mean over the sub-sample draws; frames = train/test.\n";
  return o.str();
}

nlohmann::json ResultsTable::toJson() const {
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
  for (const OperatingPoint& p : points) j["points"].push_back({{"subsample", p.subsample}, {"threshold", p.threshold}});
  j["rows"] = nlohmann::json::array();
  for (const ResultsRow& row : rows) {
    nlohmann::json r{{"test", row.label},
                     {"protocol", row.protocol},
                     {"mode", gridModeName(row.mode)},
                     {"train_frames", row.trainFrames},
                     {"test_frames", row.testFrames}};
    r["cells"] = nlohmann::json::array();
    for (const SweepPoint& p : row.cells)
      r["cells"].push_back({{"accuracy", fraction(p.accuracy.mean)},
                            {"accuracy_std", fraction(p.accuracy.std)},
                            {"completeness", fraction(p.completeness.mean)},
                            {"completeness_std", fraction(p.completeness.std)}});
    j["rows"].push_back(r);
  }
  j["seconds"] = seconds;
  return j;
}

}  // namespace digihead
