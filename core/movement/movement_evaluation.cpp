#include "movement/movement_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unordered_map>

#include "common/error.h"
#include "common/image_geometry.h"

namespace digihead {

std::vector<GoldMovement> goldFromDots(const MovementDots& dots, cv::Size frameSize) {
  const double cx = imageCentre(frameSize).x;
  std::vector<GoldMovement> g;
  g.reserve(dots.size());
  for (const auto& [frame, d] : dots.dots()) g.push_back({frame, d.x - cx});
  return g;
}

const std::vector<std::string>& goldMovementSourceNames() {
  static const std::vector<std::string> names{"annotations", "truth", "auto"};
  return names;
}

std::string goldMovementSourceName(GoldMovementSource source) {
  return goldMovementSourceNames()[static_cast<std::size_t>(source)];
}

GoldMovementSource parseGoldMovementSource(const std::string& name) {
  const auto& names = goldMovementSourceNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument("unknown gold movement source '" + name + "' (annotations, truth or auto)");
  return static_cast<GoldMovementSource>(it - names.begin());
}

std::vector<GoldMovement> loadGoldMovement(const Drive& drive, GoldMovementSource source, cv::Size frameSize) {
  AnnotationStore store(source == GoldMovementSource::Truth ? drive.truthDir() : drive.annotationsDir());
  if (source == GoldMovementSource::HandElseTruth && !store.hasMovement()) store = AnnotationStore(drive.truthDir());
  if (!store.hasMovement())
    throw InputError(store.movementPath().string(), "",
                     "no movement dots to learn from or score against (gold: " + goldMovementSourceName(source) + ")");
  return goldFromDots(store.readMovement(frameSize), frameSize);
}

DriveMethodEstimates driveMovementGold(const Drive& drive, GoldMovementSource gold) {
  const cv::Size size = drive.frameSize();
  DriveMethodEstimates d;
  d.drive = drive.name();
  d.style = driveStyle(drive.extra());
  d.frameWidth = size.width;
  d.gold = loadGoldMovement(drive, gold, size);
  return d;
}

MovementScore scoreMovement(const std::vector<GoldMovement>& gold, const std::vector<MovementEstimate>& estimates,
                            int frameWidth, const MovementClassifier& classifier) {
  MovementScore s;
  const int n = classifier.classCount();
  s.confusion.assign(static_cast<std::size_t>(n), std::vector<int>(static_cast<std::size_t>(n) + 1, 0));
  std::unordered_map<int, const MovementEstimate*> byFrame;
  for (const auto& e : estimates) byFrame[e.frame] = &e;
  double absSum = 0;
  int absCount = 0;
  std::vector<ConfidenceSample> ranked;
  for (const auto& g : gold) {
    ++s.frames;
    const MovementClass gc = classifier.classify(g.shiftX, frameWidth);
    auto& row = s.confusion[static_cast<std::size_t>(classifier.index(gc))];
    const auto it = byFrame.find(g.frame);
    if (it == byFrame.end() || !it->second->valid()) {
      ++s.noEstimate;
      ++s.missesAdjacent;
      ++s.missesExact;
      ++row.back();
      continue;
    }
    const MovementClass ec = classifier.classify(it->second->shiftX, frameWidth);
    ++row[static_cast<std::size_t>(classifier.index(ec))];
    if (!MovementClassifier::adjacent(gc, ec)) ++s.missesAdjacent;
    if (gc != ec) ++s.missesExact;
    absSum += std::abs(it->second->shiftX - g.shiftX);
    ++absCount;
    ranked.push_back({g.frame, it->second->confidence, std::abs(it->second->shiftX - g.shiftX),
                      !MovementClassifier::adjacent(gc, ec), gc != ec});
  }
  s.confidence = rankByConfidence(std::move(ranked));
  if (s.frames > 0) {
    s.errorAdjacent = static_cast<double>(s.missesAdjacent) / s.frames;
    s.errorExact = static_cast<double>(s.missesExact) / s.frames;
  }
  s.maePx = absCount > 0 ? absSum / absCount : std::nan("");
  return s;
}

namespace {

// Mann–Whitney over samples sorted by confidence, ascending: the chance that a
// sample with `positive` set is less confident than one without (ties half).
double aucOfLowConfidence(const std::vector<ConfidenceSample>& byConfidence, bool ConfidenceSample::*positive) {
  double rankSumPositive = 0;  // 1-based ranks, ties given their mean rank
  std::size_t nPositive = 0;
  for (std::size_t i = 0; i < byConfidence.size();) {
    std::size_t j = i;
    while (j < byConfidence.size() && byConfidence[j].confidence == byConfidence[i].confidence) ++j;
    const double midRank = static_cast<double>(i + j + 1) / 2.0;
    for (std::size_t k = i; k < j; ++k)
      if (byConfidence[k].*positive) {
        rankSumPositive += midRank;
        ++nPositive;
      }
    i = j;
  }
  const std::size_t nNegative = byConfidence.size() - nPositive;
  if (nPositive == 0 || nNegative == 0) return std::nan("");
  const double np = static_cast<double>(nPositive), nn = static_cast<double>(nNegative);
  // U counts the (positive, negative) pairs where the positive is the more
  // confident; the AUC of low confidence is its complement.
  const double u = rankSumPositive - np * (np + 1) / 2;
  return 1.0 - u / (np * nn);
}

nlohmann::json orNull(double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); }

}  // namespace

MovementScore::ConfidenceRanking rankByConfidence(std::vector<ConfidenceSample> samples) {
  std::sort(samples.begin(), samples.end(), [](const ConfidenceSample& a, const ConfidenceSample& b) {
    return a.confidence != b.confidence ? a.confidence < b.confidence : a.frame < b.frame;
  });
  double total = 0;
  for (const auto& x : samples) total += x.absErrorPx;
  auto shareOfLeast = [&](double fraction) {
    if (samples.empty() || !(total > 0)) return std::nan("");
    const auto n = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(samples.size())));
    double part = 0;
    for (std::size_t i = 0; i < n; ++i) part += samples[i].absErrorPx;
    return part / total;
  };
  MovementScore::ConfidenceRanking r;
  r.errorShareLeast5 = shareOfLeast(0.05);
  r.errorShareLeast10 = shareOfLeast(0.10);
  r.aucAdjacent = aucOfLowConfidence(samples, &ConfidenceSample::adjacentMiss);
  r.aucExact = aucOfLowConfidence(samples, &ConfidenceSample::exactMiss);
  return r;
}

nlohmann::json MovementScore::toJson(const MovementClassifier& classifier) const {
  nlohmann::json labels = nlohmann::json::array();
  for (int i = 0; i < classifier.classCount(); ++i) labels.push_back(classifier.name(classifier.fromIndex(i)));
  labels.push_back("none");
  return {{"drive", drive},
          {"method", method},
          {"style", style},
          {"frames", frames},
          {"error_adjacent", errorAdjacent},
          {"error_exact", errorExact},
          {"mae_px", orNull(maePx)},
          {"misses_adjacent", missesAdjacent},
          {"misses_exact", missesExact},
          {"no_estimate", noEstimate},
          {"confidence",
           {{"error_share_least_5pct", orNull(confidence.errorShareLeast5)},
            {"error_share_least_10pct", orNull(confidence.errorShareLeast10)},
            {"auc_adjacent", orNull(confidence.aucAdjacent)},
            {"auc_exact", orNull(confidence.aucExact)}}},
          {"confusion", {{"rows_gold_columns_estimated", labels}, {"counts", confusion}}}};
}

MovementEvaluation::Stats describe(const std::vector<double>& v) {
  MovementEvaluation::Stats s;
  s.drives = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.max = *std::max_element(v.begin(), v.end());
  s.min = *std::min_element(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.stddev = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

MovementEvaluation evaluateMovement(const std::vector<DriveMethodEstimates>& drives, const std::vector<std::string>& methods,
                                    const MovementClassifier& classifier) {
  MovementEvaluation ev;
  ev.methods = methods;
  for (const auto& d : drives)
    for (const auto& m : methods) {
      const auto it = d.byMethod.find(m);
      MovementScore s = scoreMovement(d.gold, it == d.byMethod.end() ? std::vector<MovementEstimate>{} : it->second,
                                      d.frameWidth, classifier);
      s.drive = d.drive;
      s.method = m;
      s.style = d.style;
      ev.results.push_back(std::move(s));
    }
  auto collect = [&](const std::string& method, const std::string* style, auto field) {
    std::vector<double> v;
    for (const auto& s : ev.results)
      if (s.method == method && (!style || s.style == *style) && s.frames > 0) {
        const double x = field(s);
        if (!std::isnan(x)) v.push_back(x);
      }
    return describe(v);
  };
  std::vector<std::string> styles;
  for (const auto& d : drives)
    if (!d.style.empty() && std::find(styles.begin(), styles.end(), d.style) == styles.end()) styles.push_back(d.style);
  const auto adj = [](const MovementScore& s) { return s.errorAdjacent; };
  const auto exact = [](const MovementScore& s) { return s.errorExact; };
  const auto mae = [](const MovementScore& s) { return s.maePx; };
  for (const auto& m : methods) {
    ev.overallAdjacent[m] = collect(m, nullptr, adj);
    ev.overallExact[m] = collect(m, nullptr, exact);
    ev.overallMae[m] = collect(m, nullptr, mae);
    for (const auto& st : styles) {
      ev.styleAdjacent[st][m] = collect(m, &st, adj);
      ev.styleExact[st][m] = collect(m, &st, exact);
      ev.styleMae[st][m] = collect(m, &st, mae);
    }
  }
  return ev;
}

namespace {

nlohmann::json statsJson(const MovementEvaluation::Stats& s) {
  return {{"max", s.max}, {"min", s.min}, {"mean", s.mean}, {"stddev", s.stddev}, {"drives", s.drives}};
}

nlohmann::json summaryJson(const std::vector<std::string>& methods, const MovementEvaluation::StatsByMethod& adj,
                           const MovementEvaluation::StatsByMethod& exact, const MovementEvaluation::StatsByMethod& mae) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& m : methods)
    j[m] = {{"error_adjacent", statsJson(adj.at(m))}, {"error_exact", statsJson(exact.at(m))}, {"mae_px", statsJson(mae.at(m))}};
  return j;
}

std::string cell(double v, bool percent) {
  char buf[32];
  if (std::isnan(v)) return "-";
  std::snprintf(buf, sizeof buf, percent ? "%.2f%%" : "%.2f", percent ? 100 * v : v);
  return buf;
}

}  // namespace

nlohmann::json MovementEvaluation::toJson(const MovementClassifier& classifier) const {
  nlohmann::json j;
  j["methods"] = methods;
  j["results"] = nlohmann::json::array();
  for (const auto& s : results) j["results"].push_back(s.toJson(classifier));
  j["summary"] = summaryJson(methods, overallAdjacent, overallExact, overallMae);
  j["by_style"] = nlohmann::json::object();
  for (const auto& [style, adj] : styleAdjacent) j["by_style"][style] = summaryJson(methods, adj, styleExact.at(style), styleMae.at(style));
  return j;
}

std::string MovementEvaluation::toText() const {
  std::string out;
  auto table = [&](const std::string& title, auto field, bool percent, const StatsByMethod& overall,
                   const std::map<std::string, StatsByMethod>& byStyle) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> head{title};
    for (const auto& m : methods) head.push_back(m);
    rows.push_back(head);
    std::vector<std::string> drivesSeen;
    for (const auto& s : results)
      if (std::find(drivesSeen.begin(), drivesSeen.end(), s.drive) == drivesSeen.end()) drivesSeen.push_back(s.drive);
    for (const auto& d : drivesSeen) {
      std::vector<std::string> r{d};
      for (const auto& m : methods)
        for (const auto& s : results)
          if (s.drive == d && s.method == m) r.push_back(cell(field(s), percent));
      rows.push_back(r);
    }
    auto statRows = [&](const std::string& prefix, const StatsByMethod& st) {
      const char* names[] = {"Max", "Min", "Mean", "Standard Deviation"};
      for (int k = 0; k < 4; ++k) {
        std::vector<std::string> r{prefix + names[k]};
        for (const auto& m : methods) {
          const Stats& x = st.at(m);
          const double v = k == 0 ? x.max : k == 1 ? x.min : k == 2 ? x.mean : x.stddev;
          r.push_back(x.drives ? cell(v, percent) : "-");
        }
        rows.push_back(r);
      }
    };
    statRows("", overall);
    for (const auto& [style, st] : byStyle) statRows(style + " ", st);
    std::vector<std::size_t> width;
    for (const auto& r : rows)
      for (std::size_t c = 0; c < r.size(); ++c) {
        if (width.size() <= c) width.push_back(0);
        width[c] = std::max(width[c], r[c].size());
      }
    for (const auto& r : rows) {
      for (std::size_t c = 0; c < r.size(); ++c) {
        out += r[c];
        if (c + 1 < r.size()) out += std::string(width[c] - r[c].size() + 2, ' ');
      }
      out += '\n';
    }
    out += '\n';
  };
  table("Error rate, adjacent class tolerated (Figure 29)", [](const MovementScore& s) { return s.errorAdjacent; }, true,
        overallAdjacent, styleAdjacent);
  table("Error rate, exact class", [](const MovementScore& s) { return s.errorExact; }, true, overallExact, styleExact);
  table("Mean absolute error (px)", [](const MovementScore& s) { return s.maePx; }, false, overallMae, styleMae);
  return out;
}

std::string driveStyle(const nlohmann::json& x) {
  if (!x.is_object()) return "";
  if (x.contains("style") && x["style"].is_string()) return x["style"].get<std::string>();
  // Synthetic drives: digihead-synth writes generator.options.style.
  if (x.contains("generator") && x["generator"].is_object() && x["generator"].contains("options") &&
      x["generator"]["options"].is_object()) {
    const auto& o = x["generator"]["options"];
    if (o.contains("style") && o["style"].is_string()) return o["style"].get<std::string>();
  }
  if (x.contains("synth") && x["synth"].is_object() && x["synth"].contains("style") && x["synth"]["style"].is_string())
    return x["synth"]["style"].get<std::string>();
  return "";
}

}  // namespace digihead
