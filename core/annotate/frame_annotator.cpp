#include "annotate/frame_annotator.h"

#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "appearance/appearance_annotation.h"
#include "common/enum_names.h"

namespace digihead {

constexpr EnumName<Annotator> kAnnotatorNames[] = {
    {Annotator::Grid, "grid"}, {Annotator::Classifier, "classifier"}, {Annotator::Combined, "combined"}};

std::string annotatorName(Annotator a) { return enumName(kAnnotatorNames, a); }

Annotator annotatorFromName(const std::string& name) {
  return enumFromName(kAnnotatorNames, name, "annotator", "grid, classifier, combined");
}

namespace {

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

class GridAnnotator final : public FrameAnnotator {
 public:
  GridAnnotator(const PGridSet& set, const GridAnnotatorOptions& o) : m_classifier(set.classifier()), m_size(set.size()) {
    if (set.empty()) throw std::invalid_argument("the grid set is empty: no hand-annotated frame with a class to build it from");
    if (o.cell < 1 || o.cell > 255) throw std::invalid_argument("the cell size must be 1 to 255 pixels");
    const ThresholdRule rule(o.threshold);
    const CellLayout layout{m_size, o.cell};
    for (int i = 0; i < m_classifier.classCount(); ++i) {
      const auto cells = set.effectiveCells(m_classifier.fromIndex(i), o.cell);
      m_byClass.push_back({expandCells(classifyCells(cells, layout, rule, o.weights), layout),
                           expandCells(confidenceImage(cellValues(cells, layout, o.weights)), layout)});
    }
  }
  Annotator kind() const override { return Annotator::Grid; }
  const MovementClassifier& classifier() const override { return m_classifier; }
  bool readsPixels() const override { return false; }
  void checkFrameSize(cv::Size size) const override {
    if (size != m_size)
      throw std::invalid_argument("the grids are " + sizeText(m_size) + " but the drive's frames are " + sizeText(size));
  }
  FrameAnnotation annotate(const cv::Mat&, MovementClass cls, bool withConfidence) const override {
    const FrameAnnotation& a = m_byClass[static_cast<std::size_t>(m_classifier.index(cls))];
    return {a.mask, withConfidence ? a.confidence : cv::Mat()};  // shared pixels: a class's frames are alike
  }

 private:
  MovementClassifier m_classifier;
  cv::Size m_size;
  std::vector<FrameAnnotation> m_byClass;  // by classifier index
};

class AppearanceAnnotator final : public FrameAnnotator {
 public:
  AppearanceAnnotator(AppearanceModel model, Annotator kind, double threshold)
      : m_model(std::move(model)), m_kind(kind), m_rule(threshold) {
    if (m_model.empty()) throw std::invalid_argument("the appearance model is not trained");
    if (kind == Annotator::Grid) throw std::invalid_argument("the grid annotator is the grids', not the appearance model's");
  }
  Annotator kind() const override { return m_kind; }
  const MovementClassifier& classifier() const override { return m_model.classifier(); }
  bool readsPixels() const override { return true; }
  void checkFrameSize(cv::Size size) const override {
    if (m_model.hasPrior() && m_model.frameSize() != size)
      throw std::invalid_argument("the model was trained on " + sizeText(m_model.frameSize()) + " frames but the drive's are " +
                                  sizeText(size));
  }
  FrameAnnotation annotate(const cv::Mat& bgr, MovementClass cls, bool withConfidence) const override {
    const ConfidenceBlend blend = m_kind == Annotator::Combined ? ConfidenceBlend::MeanWithGrid : ConfidenceBlend::ClassifierOnly;
    AppearanceFrameAnnotation a = annotateFrame(m_model, bgr, cls, m_rule, blend, {}, withConfidence);
    return {std::move(a.mask), std::move(a.confidenceImage)};
  }

 private:
  AppearanceModel m_model;
  Annotator m_kind;
  ThresholdRule m_rule;
};

// Uncovered drive pixels: unsure, and a confidence of P(safe) = 0.5 that a
// review queue reads as doubt.
constexpr double kUncoveredConfidence = 128;

class AlignedAnnotator final : public FrameAnnotator {
 public:
  AlignedAnnotator(std::unique_ptr<FrameAnnotator> inner, const FrameAlignment& alignment)
      : m_inner(std::move(inner)), m_alignment(alignment) {
    if (!m_inner) throw std::invalid_argument("camera alignment: no annotator to align");
    m_inner->checkFrameSize(m_alignment.reference().frame);
    if (m_inner->readsPixels()) return;
    const MovementClassifier& c = m_inner->classifier();
    for (int i = 0; i < c.classCount(); ++i) {
      m_byClass.push_back(toDrive(m_inner->annotate({}, c.fromIndex(i), false)));
      m_byClassWithConfidence.push_back(toDrive(m_inner->annotate({}, c.fromIndex(i), true)));
    }
  }
  Annotator kind() const override { return m_inner->kind(); }
  const MovementClassifier& classifier() const override { return m_inner->classifier(); }
  bool readsPixels() const override { return m_inner->readsPixels(); }
  void checkFrameSize(cv::Size size) const override {
    if (size != m_alignment.drive().frame)
      throw std::invalid_argument("the annotator was aligned to " + sizeText(m_alignment.drive().frame) +
                                  " frames but the drive's are " + sizeText(size));
  }
  FrameAnnotation annotate(const cv::Mat& bgr, MovementClass cls, bool withConfidence) const override {
    if (!m_inner->readsPixels()) {
      const auto& byClass = withConfidence ? m_byClassWithConfidence : m_byClass;
      return byClass[static_cast<std::size_t>(m_inner->classifier().index(cls))];
    }
    return toDrive(m_inner->annotate(m_alignment.frameToReference(bgr), cls, withConfidence));
  }

 private:
  FrameAnnotation toDrive(const FrameAnnotation& a) const {
    FrameAnnotation out;
    out.mask = m_alignment.toDriveFrame(a.mask, cv::INTER_NEAREST, 0);
    if (!a.confidence.empty()) out.confidence = m_alignment.toDriveFrame(a.confidence, cv::INTER_LINEAR, kUncoveredConfidence);
    return out;
  }

  std::unique_ptr<FrameAnnotator> m_inner;
  FrameAlignment m_alignment;
  std::vector<FrameAnnotation> m_byClass, m_byClassWithConfidence;  // by classifier index, when no pixels are read
};

}  // namespace

std::unique_ptr<FrameAnnotator> makeAlignedAnnotator(std::unique_ptr<FrameAnnotator> inner, const FrameAlignment& alignment) {
  if (alignment.identity()) return inner;
  return std::make_unique<AlignedAnnotator>(std::move(inner), alignment);
}

std::unique_ptr<FrameAnnotator> makeGridAnnotator(const PGridSet& set, const GridAnnotatorOptions& options) {
  return std::make_unique<GridAnnotator>(set, options);
}

std::unique_ptr<FrameAnnotator> makeAppearanceAnnotator(AppearanceModel model, Annotator kind, double threshold) {
  return std::make_unique<AppearanceAnnotator>(std::move(model), kind, threshold);
}

}  // namespace digihead
