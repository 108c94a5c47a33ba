#include "option_lists.h"

#include <sstream>
#include <stdexcept>

namespace digihead::cli {

std::vector<std::string> splitList(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, separator);) out.push_back(item);
  return out;
}

std::vector<double> fractionList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (const std::string& item : splitList(text)) {
    double v = 0;
    try {
      std::size_t used = 0;
      v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument(option + " item '" + item + "' is not a number");
    }
    if (!(v > 0 && v <= 1)) throw std::invalid_argument(option + " values must be in (0, 1]");
    out.push_back(v);
  }
  return out;
}

std::vector<GridMode> gridModeList(const std::string& text) {
  std::vector<GridMode> out;
  for (const std::string& m : splitList(text)) out.push_back(gridModeFromName(m));
  return out;
}

}  // namespace digihead::cli
