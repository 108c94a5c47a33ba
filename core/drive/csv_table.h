#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace digihead {

/// A small, strict reader for the project's numeric CSV files (accel.csv,
/// movement.csv, detection output). Accepts a UTF-8 BOM, CRLF line ends and
/// blank trailing lines; every value error names the file, the line and the
/// column. Quoted fields are not part of our formats and are rejected.
class CsvTable {
 public:
  /// Reads and tokenises `path`; the first non-empty line is the header.
  /// @throws InputError if the file cannot be read or has no header.
  static CsvTable read(const std::filesystem::path& path);
  /// Same, from text already in memory (`name` is used in messages).
  static CsvTable parse(const std::string& text, const std::string& name);

  const std::vector<std::string>& header() const { return m_header; }
  std::size_t rowCount() const { return m_rows.size(); }

  /// Index of a column by its header name, or -1.
  int column(const std::string& name) const;
  /// Like column() but throws an InputError naming the header line if absent.
  int requireColumn(const std::string& name) const;

  /// The 1-based line number of row `r` in the file (for messages).
  int lineOf(std::size_t r) const { return m_lines[r]; }
  const std::string& cell(std::size_t r, int c) const { return m_rows[r][static_cast<std::size_t>(c)]; }

  /// A finite double; NaN, inf, empty and non-numeric cells are errors.
  double number(std::size_t r, int c) const;
  /// An integer; a fractional or out-of-range value is an error.
  long long integer(std::size_t r, int c) const;

  const std::string& name() const { return m_name; }

 private:
  std::string m_name;
  std::vector<std::string> m_header;
  std::vector<std::vector<std::string>> m_rows;
  std::vector<int> m_lines;
};

}  // namespace digihead
