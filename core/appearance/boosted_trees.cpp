#include "appearance/boosted_trees.h"

#include <cstring>
#include <stdexcept>

#include <xgboost/c_api.h>

#include "appearance/binary_io.h"

namespace digihead {

namespace {

void check(int rc, const char* what) {
  if (rc != 0) throw std::runtime_error(std::string("XGBoost ") + what + ": " + XGBGetLastError());
}

struct DMatrix {
  DMatrixHandle h = nullptr;
  ~DMatrix() {
    if (h) XGDMatrixFree(h);
  }
};

}  // namespace

struct BoostedTrees::Booster {
  BoosterHandle h = nullptr;
  ~Booster() {
    if (h) XGBoosterFree(h);
  }
};

BoostedTrees BoostedTrees::train(const cv::Mat& samples, const std::vector<std::uint8_t>& labels, const Options& o,
                                 const JobControl& job) {
  if (samples.empty() || samples.type() != CV_32FC1 || !samples.isContinuous())
    throw std::invalid_argument("boosted trees: samples must be a continuous non-empty CV_32FC1 matrix");
  if (static_cast<std::size_t>(samples.rows) != labels.size()) throw std::invalid_argument("boosted trees: one label per row");
  double count[2] = {0, 0};
  for (std::uint8_t l : labels) {
    if (l > 1) throw std::invalid_argument("boosted trees: labels must be 0 or 1");
    ++count[l];
  }
  if (count[0] == 0 || count[1] == 0) throw std::invalid_argument("boosted trees: need both safe and unsafe samples");
  if (o.rounds < 1 || o.maxDepth < 1) throw std::invalid_argument("boosted trees: rounds and depth must be positive");

  DMatrix d;
  check(XGDMatrixCreateFromMat(samples.ptr<float>(), static_cast<bst_ulong>(samples.rows), static_cast<bst_ulong>(samples.cols),
                               std::numeric_limits<float>::quiet_NaN(), &d.h),
        "matrix");
  std::vector<float> y(labels.size()), w(labels.size());
  const double total = count[0] + count[1];
  for (std::size_t i = 0; i < labels.size(); ++i) {
    y[i] = labels[i];
    w[i] = static_cast<float>(0.5 * total / count[labels[i]]);  // each label half the weight
  }
  check(XGDMatrixSetFloatInfo(d.h, "label", y.data(), y.size()), "labels");
  check(XGDMatrixSetFloatInfo(d.h, "weight", w.data(), w.size()), "weights");

  BoostedTrees t;
  t.m_booster = std::make_shared<Booster>();
  check(XGBoosterCreate(&d.h, 1, &t.m_booster->h), "create");
  const auto set = [&](const char* k, const std::string& v) { check(XGBoosterSetParam(t.m_booster->h, k, v.c_str()), k); };
  set("objective", "binary:logistic");
  set("tree_method", "hist");
  set("max_depth", std::to_string(o.maxDepth));
  set("eta", std::to_string(o.learningRate));
  set("subsample", std::to_string(o.rowFraction));
  set("max_bin", std::to_string(o.bins));
  set("seed", std::to_string(o.seed & 0x7fffffff));
  set("verbosity", "0");
  if (o.threads > 0) set("nthread", std::to_string(o.threads));
  for (int r = 0; r < o.rounds; ++r) {
    if (job.stopRequested()) throw JobCancelled{};
    check(XGBoosterUpdateOneIter(t.m_booster->h, r, d.h), "training round");
    job.report(static_cast<std::size_t>(r + 1), static_cast<std::size_t>(o.rounds));
  }
  set("nthread", "1");  // prediction runs one frame per worker
  t.m_featureCount = samples.cols;
  t.m_rounds = o.rounds;
  return t;
}

void BoostedTrees::predictRows(const float* rows, std::size_t count, std::size_t stride, float* out) const {
  if (empty()) throw std::invalid_argument("boosted trees: not trained");
  if (count == 0) return;
  const std::string values = "{\"data\": [" + std::to_string(reinterpret_cast<std::uintptr_t>(rows)) +
                             ", true], \"shape\": [" + std::to_string(count) + ", " + std::to_string(m_featureCount) +
                             "], \"strides\": [" + std::to_string(stride * sizeof(float)) + ", " +
                             std::to_string(sizeof(float)) + "], \"typestr\": \"<f4\", \"version\": 3}";
  static const char* config =
      "{\"type\": 0, \"training\": false, \"iteration_begin\": 0, \"iteration_end\": 0, \"strict_shape\": false, \"cache_id\": 0, "
      "\"missing\": NaN}";
  const bst_ulong* shape = nullptr;
  bst_ulong dim = 0;
  const float* result = nullptr;
  check(XGBoosterPredictFromDense(m_booster->h, values.c_str(), config, nullptr, &shape, &dim, &result), "prediction");
  std::memcpy(out, result, count * sizeof(float));  // XGBoost's buffer is thread-local and reused
}

void BoostedTrees::serialise(std::string& out) const {
  if (empty()) throw std::invalid_argument("boosted trees: not trained");
  bst_ulong len = 0;
  const char* buf = nullptr;
  check(XGBoosterSaveModelToBuffer(m_booster->h, "{\"format\": \"ubj\"}", &len, &buf), "save");
  binary_io::put<std::int32_t>(out, m_featureCount);
  binary_io::put<std::int32_t>(out, m_rounds);
  binary_io::put<std::uint64_t>(out, static_cast<std::uint64_t>(len));
  out.append(buf, static_cast<std::size_t>(len));
}

BoostedTrees BoostedTrees::deserialise(const std::string& data, std::size_t& pos) {
  BoostedTrees t;
  t.m_featureCount = binary_io::get<std::int32_t>(data, pos);
  t.m_rounds = binary_io::get<std::int32_t>(data, pos);
  const std::uint64_t len = binary_io::get<std::uint64_t>(data, pos);
  if (t.m_featureCount < 1 || t.m_featureCount > 1000 || t.m_rounds < 1) throw std::runtime_error("boosted trees header out of range");
  if (len > data.size() - pos) throw std::runtime_error("truncated at byte " + std::to_string(data.size()));
  t.m_booster = std::make_shared<Booster>();
  check(XGBoosterCreate(nullptr, 0, &t.m_booster->h), "create");
  check(XGBoosterLoadModelFromBuffer(t.m_booster->h, data.data() + pos, static_cast<bst_ulong>(len)), "load");
  check(XGBoosterSetParam(t.m_booster->h, "nthread", "1"), "nthread");
  pos += static_cast<std::size_t>(len);
  return t;
}

bool BoostedTrees::operator==(const BoostedTrees& o) const {
  if (empty() || o.empty()) return empty() == o.empty();
  std::string a, b;
  serialise(a);
  o.serialise(b);
  return a == b;
}

}  // namespace digihead
