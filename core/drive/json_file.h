#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace digihead {

/// The JSON document in `path`; `description` names it in the error for a
/// file that cannot be opened ("cannot open the <description>").
/// @throws InputError naming the file, and for a syntax error its line
nlohmann::json readJsonFile(const std::filesystem::path& path, const std::string& description);

/// The JSON document `text` read from `file` (named in the errors).
/// @throws InputError naming the file, and for a syntax error its line
nlohmann::json parseJsonText(const std::string& text, const std::string& file);

/// Checks a versioned file's header: an object whose "format" is `format`
/// and whose integer "version" is 1 … `maxVersion`. `description` names the
/// kind of file in the error ("not an accelerometer model").
/// @throws InputError naming the file and the key
void requireFormatAndVersion(const nlohmann::json& j, const std::string& file, const std::string& format, int maxVersion,
                             const std::string& description);

}  // namespace digihead
