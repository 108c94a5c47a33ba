#include "interop/label_format.h"

#include <stdexcept>

namespace digihead {

std::string labelFormatName(LabelFormat f) {
  switch (f) {
    case LabelFormat::Coco: return "coco";
    case LabelFormat::Cvat: return "cvat";
    case LabelFormat::Voc: return "voc";
    case LabelFormat::Cityscapes: return "cityscapes";
    case LabelFormat::Labelme: return "labelme";
    case LabelFormat::Camvid: return "camvid";
  }
  return "?";
}

LabelFormat labelFormatFromName(std::string_view name) {
  for (LabelFormat f : {LabelFormat::Coco, LabelFormat::Cvat, LabelFormat::Voc, LabelFormat::Cityscapes, LabelFormat::Labelme,
                        LabelFormat::Camvid})
    if (labelFormatName(f) == name) return f;
  throw std::invalid_argument("unknown label format '" + std::string(name) +
                              "' (coco, cvat, voc, cityscapes, labelme, camvid)");
}

}  // namespace digihead
