#include "appearance/random_forest.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "appearance/binary_io.h"

namespace digihead {

namespace {

// Features quantised once: bin(x) = number of edges below x, so that
// "bin ≤ b" is exactly "x ≤ edges[b]" — the float test prediction uses.
struct BinnedSamples {
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> bins;          // rows × cols, row-major
  std::vector<std::vector<float>> edges;   // per feature, ascending, unique
};

BinnedSamples binSamples(const cv::Mat& samples, int binCount) {
  BinnedSamples b;
  b.rows = samples.rows;
  b.cols = samples.cols;
  b.bins.resize(static_cast<std::size_t>(b.rows) * static_cast<std::size_t>(b.cols));
  b.edges.resize(static_cast<std::size_t>(b.cols));
  const int stride = std::max(1, b.rows / 20000);  // quantiles from ≤ 20,000 rows
  std::vector<float> v;
  for (int f = 0; f < b.cols; ++f) {
    v.clear();
    for (int r = 0; r < b.rows; r += stride) v.push_back(samples.at<float>(r, f));
    std::sort(v.begin(), v.end());
    std::vector<float>& e = b.edges[static_cast<std::size_t>(f)];
    for (int i = 1; i < binCount; ++i) {
      const float x = v[static_cast<std::size_t>(static_cast<double>(i) * static_cast<double>(v.size()) / binCount)];
      if (x < v.back() && (e.empty() || x > e.back())) e.push_back(x);  // the top edge would make an empty bin
    }
    for (int r = 0; r < b.rows; ++r) {
      const float x = samples.at<float>(r, f);
      b.bins[static_cast<std::size_t>(r) * static_cast<std::size_t>(b.cols) + static_cast<std::size_t>(f)] =
          static_cast<std::uint8_t>(std::lower_bound(e.begin(), e.end(), x) - e.begin());
    }
  }
  return b;
}

std::uint64_t below(std::mt19937_64& rng, std::uint64_t n) { return rng() % n; }

struct TreeBuilder {
  const BinnedSamples& data;
  const std::vector<std::uint8_t>& labels;
  const RandomForest::Options& o;
  double wSafe, wUnsafe;
  int featuresPerSplit;
  const JobControl& job;

  std::vector<RandomForest::Node> build(std::uint64_t treeSeed) const {
    std::mt19937_64 rng(treeSeed);
    // Rows without replacement: a partial Fisher–Yates shuffle.
    std::vector<std::int32_t> idx(static_cast<std::size_t>(data.rows));
    std::iota(idx.begin(), idx.end(), 0);
    const std::size_t take = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::llround(o.rowFraction * data.rows)), 1, idx.size());
    for (std::size_t i = 0; i < take; ++i) std::swap(idx[i], idx[i + below(rng, idx.size() - i)]);
    idx.resize(take);

    std::vector<int> features(static_cast<std::size_t>(data.cols));
    std::vector<std::uint32_t> hs(256), hu(256);
    std::vector<RandomForest::Node> nodes(1);
    struct Task {
      std::int32_t node;
      std::size_t begin, end;
      int depth;
    };
    std::vector<Task> stack{{0, 0, idx.size(), 0}};
    const auto gini = [&](double s, double u) {
      const double w = s * wSafe + u * wUnsafe;
      if (w <= 0) return 0.0;
      const double p = s * wSafe / w;
      return 2 * w * p * (1 - p);
    };
    while (!stack.empty()) {
      const Task t = stack.back();
      stack.pop_back();
      if (job.stopRequested()) throw JobCancelled{};
      std::uint32_t nS = 0;
      for (std::size_t i = t.begin; i < t.end; ++i) nS += labels[static_cast<std::size_t>(idx[i])];
      const std::uint32_t n = static_cast<std::uint32_t>(t.end - t.begin), nU = n - nS;
      RandomForest::Node& leaf = nodes[static_cast<std::size_t>(t.node)];
      leaf.feature = -1;
      leaf.value = static_cast<float>(nS * wSafe / (nS * wSafe + nU * wUnsafe));
      if (t.depth >= o.maxDepth || n < static_cast<std::uint32_t>(2 * o.minLeaf) || nS == 0 || nU == 0) continue;

      std::iota(features.begin(), features.end(), 0);
      const double parent = gini(nS, nU);
      double best = parent - 1e-12;
      int bestF = -1, bestB = -1;
      for (int k = 0; k < featuresPerSplit; ++k) {
        std::swap(features[static_cast<std::size_t>(k)],
                  features[static_cast<std::size_t>(k) + below(rng, features.size() - static_cast<std::size_t>(k))]);
        const int f = features[static_cast<std::size_t>(k)];
        const int nb = static_cast<int>(data.edges[static_cast<std::size_t>(f)].size()) + 1;
        if (nb < 2) continue;
        std::fill_n(hs.begin(), nb, 0u);
        std::fill_n(hu.begin(), nb, 0u);
        for (std::size_t i = t.begin; i < t.end; ++i) {
          const std::size_t r = static_cast<std::size_t>(idx[i]);
          const std::uint8_t b = data.bins[r * static_cast<std::size_t>(data.cols) + static_cast<std::size_t>(f)];
          (labels[r] ? hs : hu)[b]++;
        }
        std::uint32_t ls = 0, lu = 0;
        for (int b = 0; b + 1 < nb; ++b) {
          ls += hs[static_cast<std::size_t>(b)];
          lu += hu[static_cast<std::size_t>(b)];
          const std::uint32_t nl = ls + lu;
          if (nl < static_cast<std::uint32_t>(o.minLeaf)) continue;
          if (n - nl < static_cast<std::uint32_t>(o.minLeaf)) break;
          const double g = gini(ls, lu) + gini(nS - ls, nU - lu);
          if (g < best) {
            best = g;
            bestF = f;
            bestB = b;
          }
        }
      }
      if (bestF < 0) continue;
      // Partition rows: bin ≤ bestB first.
      const auto mid = std::partition(idx.begin() + static_cast<std::ptrdiff_t>(t.begin),
                                      idx.begin() + static_cast<std::ptrdiff_t>(t.end), [&](std::int32_t r) {
                                        return data.bins[static_cast<std::size_t>(r) * static_cast<std::size_t>(data.cols) +
                                                         static_cast<std::size_t>(bestF)] <= bestB;
                                      });
      const std::size_t m = static_cast<std::size_t>(mid - idx.begin());
      const std::int32_t left = static_cast<std::int32_t>(nodes.size());
      RandomForest::Node& split = nodes[static_cast<std::size_t>(t.node)];
      split.feature = bestF;
      split.threshold = data.edges[static_cast<std::size_t>(bestF)][static_cast<std::size_t>(bestB)];
      split.left = left;
      nodes.resize(nodes.size() + 2);
      stack.push_back({left + 1, m, t.end, t.depth + 1});
      stack.push_back({left, t.begin, m, t.depth + 1});
    }
    return nodes;
  }
};

}  // namespace

RandomForest RandomForest::train(const cv::Mat& samples, const std::vector<std::uint8_t>& labels, const Options& o,
                                 const JobControl& job) {
  if (samples.empty() || samples.type() != CV_32FC1) throw std::invalid_argument("forest: samples must be non-empty CV_32FC1");
  if (static_cast<std::size_t>(samples.rows) != labels.size()) throw std::invalid_argument("forest: one label per sample row");
  if (o.trees < 1 || o.maxDepth < 1 || o.minLeaf < 1 || o.bins < 2 || o.bins > 256 || !(o.rowFraction > 0 && o.rowFraction <= 1))
    throw std::invalid_argument("forest: bad options");
  std::size_t safe = 0;
  for (std::uint8_t l : labels) {
    if (l > 1) throw std::invalid_argument("forest: labels must be 0 (unsafe) or 1 (safe)");
    safe += l;
  }
  if (safe == 0 || safe == labels.size()) throw std::invalid_argument("forest: training needs both safe and unsafe samples");
  if (job.stopRequested()) throw JobCancelled{};

  const BinnedSamples data = binSamples(samples.isContinuous() ? samples : samples.clone(), o.bins);
  const int fps = o.featuresPerSplit > 0 ? std::min(o.featuresPerSplit, samples.cols)
                                         : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(samples.cols))));
  const TreeBuilder builder{data, labels, o, 0.5 / static_cast<double>(safe),
                            0.5 / static_cast<double>(labels.size() - safe), fps, job};
  std::vector<std::vector<Node>> trees(static_cast<std::size_t>(o.trees));
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(0, o.trees, [&](int t) {
    trees[static_cast<std::size_t>(t)] = builder.build(o.seed ^ (static_cast<std::uint64_t>(t + 1) * 0x9E3779B97F4A7C15ull));
    job.report(++done, static_cast<std::size_t>(o.trees));
  });

  RandomForest f;
  f.m_featureCount = samples.cols;
  for (const auto& t : trees) {
    const std::int32_t base = static_cast<std::int32_t>(f.m_nodes.size());
    f.m_roots.push_back(base);
    for (Node n : t) {
      if (n.feature >= 0) n.left += base;
      f.m_nodes.push_back(n);
    }
  }
  f.prepareWalk();
  return f;
}

float RandomForest::predict(const float* row) const {
  float sum = 0;
  for (std::int32_t n : m_roots) {
    const Node* node = &m_nodes[static_cast<std::size_t>(n)];
    while (node->feature >= 0) node = &m_nodes[static_cast<std::size_t>(node->left + (row[node->feature] > node->threshold ? 1 : 0))];
    sum += node->value;
  }
  return m_roots.empty() ? 0.5f : sum / static_cast<float>(m_roots.size());
}

void RandomForest::predict(const cv::Mat& samples, cv::Mat& out) const {
  if (samples.type() != CV_32FC1 || samples.cols != m_featureCount)
    throw std::invalid_argument("forest: samples must be CV_32FC1 with " + std::to_string(m_featureCount) + " columns");
  out.create(samples.rows, 1, CV_32FC1);
  const cv::Mat s = samples.isContinuous() ? samples : samples.clone();
  predictRows(s.ptr<float>(), static_cast<std::size_t>(s.rows), static_cast<std::size_t>(s.cols), out.ptr<float>());
}

void RandomForest::prepareWalk() {
  // Leaves loop to themselves (feature 0, threshold +∞: x > +∞ is false for
  // every x, NaN included), so a walk of a tree's depth steps ends on the same
  // leaf as the branching walk, without a data-dependent branch.
  m_walk = m_nodes;
  m_depth.assign(m_roots.size(), 0);
  for (std::size_t i = 0; i < m_walk.size(); ++i)
    if (m_walk[i].feature < 0) {
      m_walk[i].feature = 0;
      m_walk[i].threshold = std::numeric_limits<float>::infinity();
      m_walk[i].left = static_cast<std::int32_t>(i);
    }
  // Height of every node, children first (they always come after their
  // parent, so one backward pass; a tree's depth is its root's height).
  std::vector<std::int32_t> height(m_nodes.size(), 0);
  for (std::size_t i = m_nodes.size(); i-- > 0;) {
    const Node& n = m_nodes[i];
    if (n.feature >= 0)
      height[i] = 1 + std::max(height[static_cast<std::size_t>(n.left)], height[static_cast<std::size_t>(n.left) + 1]);
  }
  for (std::size_t t = 0; t < m_roots.size(); ++t) m_depth[t] = height[static_cast<std::size_t>(m_roots[t])];
}

void RandomForest::predictRows(const float* rows, std::size_t count, std::size_t stride, float* out) const {
  // Chunks of rows tree by tree (a tree's nodes stay in cache over the chunk);
  // inside a chunk, groups of kGroup rows walk in lockstep, their positions in
  // registers and their loads independent, so they overlap. Neighbouring
  // blocks take similar paths, so a group often rests on its leaves before the
  // tree's depth: it stops when no walk moved. Each row's sum still adds the
  // trees in order, so it is bit for bit predict(row).
  constexpr std::size_t kChunk = 64, kGroup = 8;
  float sum[kChunk];
  const Node* walk = m_walk.data();
  const float trees = static_cast<float>(m_roots.size());
  for (std::size_t c0 = 0; c0 < count; c0 += kChunk) {
    const std::size_t n = std::min(kChunk, count - c0);
    std::fill_n(sum, n, 0.0f);
    for (std::size_t t = 0; t < m_roots.size(); ++t) {
      const std::int32_t depth = m_depth[t];
      std::size_t g = 0;
      for (; g + kGroup <= n; g += kGroup) {
        const float* base = rows + (c0 + g) * stride;
        std::int32_t idx[kGroup];
        for (std::size_t i = 0; i < kGroup; ++i) idx[i] = m_roots[t];
        for (std::int32_t d = 0; d < depth; ++d) {
          std::int32_t moved = 0;
#pragma GCC unroll 8
          for (std::size_t i = 0; i < kGroup; ++i) {
            const Node& node = walk[idx[i]];
            const std::int32_t next = node.left + (base[i * stride + static_cast<std::size_t>(node.feature)] > node.threshold ? 1 : 0);
            moved |= next ^ idx[i];
            idx[i] = next;
          }
          if (moved == 0) break;
        }
        for (std::size_t i = 0; i < kGroup; ++i) sum[g + i] += walk[idx[i]].value;
      }
      for (; g < n; ++g) {  // the chunk's last rows, one by one
        const float* row = rows + (c0 + g) * stride;
        std::int32_t idx = m_roots[t];
        for (std::int32_t d = 0; d < depth; ++d) {
          const Node& node = walk[idx];
          idx = node.left + (row[node.feature] > node.threshold ? 1 : 0);
        }
        sum[g] += walk[idx].value;
      }
    }
    for (std::size_t i = 0; i < n; ++i) out[c0 + i] = m_roots.empty() ? 0.5f : sum[i] / trees;
  }
}

void RandomForest::serialise(std::string& out) const {
  binary_io::put<std::int32_t>(out, m_featureCount);
  binary_io::put<std::int32_t>(out, static_cast<std::int32_t>(m_roots.size()));
  binary_io::put<std::int32_t>(out, static_cast<std::int32_t>(m_nodes.size()));
  for (std::int32_t r : m_roots) binary_io::put(out, r);
  for (const Node& n : m_nodes) {
    binary_io::put(out, n.feature);
    binary_io::put(out, n.threshold);
    binary_io::put(out, n.left);
    binary_io::put(out, n.value);
  }
}

RandomForest RandomForest::deserialise(const std::string& data, std::size_t& pos) {
  RandomForest f;
  f.m_featureCount = binary_io::get<std::int32_t>(data, pos);
  const std::int32_t trees = binary_io::get<std::int32_t>(data, pos);
  const std::int32_t nodes = binary_io::get<std::int32_t>(data, pos);
  if (f.m_featureCount < 1 || f.m_featureCount > 4096 || trees < 1 || trees > 100000 || nodes < trees ||
      static_cast<std::size_t>(nodes) > data.size())
    throw std::runtime_error("forest header out of range");
  for (std::int32_t t = 0; t < trees; ++t) {
    const std::int32_t r = binary_io::get<std::int32_t>(data, pos);
    if (r < 0 || r >= nodes) throw std::runtime_error("tree root out of range");
    f.m_roots.push_back(r);
  }
  f.m_nodes.resize(static_cast<std::size_t>(nodes));
  for (std::int32_t i = 0; i < nodes; ++i) {
    Node& n = f.m_nodes[static_cast<std::size_t>(i)];
    n.feature = binary_io::get<std::int32_t>(data, pos);
    n.threshold = binary_io::get<float>(data, pos);
    n.left = binary_io::get<std::int32_t>(data, pos);
    n.value = binary_io::get<float>(data, pos);
    if (n.feature >= f.m_featureCount || n.feature < -1) throw std::runtime_error("node " + std::to_string(i) + ": bad feature");
    // Children come after their parent, so a walk always ends.
    if (n.feature >= 0 && (n.left <= i || n.left + 1 >= nodes)) throw std::runtime_error("node " + std::to_string(i) + ": bad child");
    if (n.feature < 0 && !(n.value >= 0 && n.value <= 1)) throw std::runtime_error("node " + std::to_string(i) + ": bad value");
    if (n.feature >= 0 && !std::isfinite(n.threshold)) throw std::runtime_error("node " + std::to_string(i) + ": bad threshold");
  }
  f.prepareWalk();
  return f;
}

bool RandomForest::operator==(const RandomForest& o) const {
  if (m_featureCount != o.m_featureCount || m_roots != o.m_roots || m_nodes.size() != o.m_nodes.size()) return false;
  for (std::size_t i = 0; i < m_nodes.size(); ++i) {
    const Node &a = m_nodes[i], &b = o.m_nodes[i];
    if (a.feature != b.feature || a.left != b.left || std::memcmp(&a.threshold, &b.threshold, sizeof(float)) != 0 ||
        std::memcmp(&a.value, &b.value, sizeof(float)) != 0)
      return false;
  }
  return true;
}

}  // namespace digihead
