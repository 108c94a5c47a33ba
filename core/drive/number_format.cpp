#include "drive/number_format.h"

#include <charconv>

namespace digihead {

std::string formatNumber(double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, p);
}

}  // namespace digihead
