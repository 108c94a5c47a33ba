#include "common/error.h"

namespace digihead {
namespace {
std::string compose(const std::string& file, const std::string& where, const std::string& what) {
  std::string s;
  s.reserve(file.size() + where.size() + what.size() + 4);
  s.append(file);
  if (!where.empty()) s.append(": ").append(where);
  s.append(": ").append(what);
  return s;
}
}  // namespace

InputError::InputError(std::string file, std::string where, const std::string& what)
    : std::runtime_error(compose(file, where, what)), m_file(std::move(file)), m_where(std::move(where)) {}

OutputError::OutputError(std::string file, const std::string& what)
    : std::runtime_error(compose(file, "", what)), m_file(std::move(file)) {}

}  // namespace digihead
