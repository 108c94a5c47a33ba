#include "drive/json_file.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace digihead {

nlohmann::json parseJsonText(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset where parsing stopped; turn it into a line for humans.
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    throw InputError(file, "line " + std::to_string(line), std::string("not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // The parser also throws out_of_range, e.g. for a number like 1e999.
    throw InputError(file, "", std::string("not valid JSON: ") + e.what());
  }
}

nlohmann::json readJsonFile(const std::filesystem::path& path, const std::string& description) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the " + description);
  std::stringstream ss;
  ss << in.rdbuf();
  return parseJsonText(ss.str(), path.string());
}

void requireFormatAndVersion(const nlohmann::json& j, const std::string& file, const std::string& format, int maxVersion,
                             const std::string& description) {
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != format)
    throw InputError(file, "key 'format'", "not " + description + " (expected \"" + format + "\")");
  if (!j.contains("version") || !j["version"].is_number_integer())
    throw InputError(file, "key 'version'", "missing or not an integer");
  const auto v = j["version"].get<long long>();
  if (v < 1 || v > maxVersion)
    throw InputError(file, "key 'version'", "version " + std::to_string(v) + " is not supported (this build reads 1 … " +
                                                std::to_string(maxVersion) + ")");
}

}  // namespace digihead
