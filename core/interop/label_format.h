#pragma once

#include <string>
#include <string_view>

namespace digihead {

/// The label formats of other tools that DigiHead exports to and imports
/// from (docs/formats.md, "Label formats of other tools").
enum class LabelFormat {
  Coco,        ///< COCO instances JSON, compressed RLE (export, import)
  Cvat,        ///< CVAT "Segmentation mask 1.1" (export, import)
  Voc,         ///< Pascal VOC palette PNGs (export, import)
  Cityscapes,  ///< Cityscapes labelIds PNGs (export, import)
  Labelme,     ///< labelme JSON polygons (export, import)
  Camvid,      ///< CamVid colour label PNGs (import only)
};

/// "coco", "cvat", "voc", "cityscapes", "labelme", "camvid".
std::string labelFormatName(LabelFormat f);
/// @throws std::invalid_argument naming the formats
LabelFormat labelFormatFromName(std::string_view name);

}  // namespace digihead
