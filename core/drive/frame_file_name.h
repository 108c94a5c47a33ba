#pragma once

#include <string>
#include <string_view>

namespace digihead {

/// The file name of frame `frame` in every per-frame folder of a drive
/// (frames/, truth/regions/, annotations/regions/, auto-annotation output):
/// six-digit zero-padded number and `extension`, e.g. "000042.png". One
/// definition, so a frame's image, masks and overlays always pair up.
std::string frameFileName(int frame, std::string_view extension);

}  // namespace digihead
