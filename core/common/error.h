#pragma once

#include <stdexcept>
#include <string>

namespace digihead {

/// An error in data the user gave us: it always names the file and, where one
/// exists, the place in it (line, column, frame), so the message alone is
/// enough to find and fix the problem.
class InputError : public std::runtime_error {
 public:
  /// @param file  the file (or folder) at fault
  /// @param where the place inside it, e.g. "line 12, column 'lateral'"; may be empty
  /// @param what  what is wrong
  InputError(std::string file, std::string where, const std::string& what);

  const std::string& file() const { return m_file; }
  const std::string& where() const { return m_where; }

 private:
  std::string m_file;
  std::string m_where;
};

/// A failure to write output (unwritable folder, full disk). Whatever was
/// saved before under the same name is still intact when this is thrown.
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string file, const std::string& what);
  const std::string& file() const { return m_file; }

 private:
  std::string m_file;
};

}  // namespace digihead
