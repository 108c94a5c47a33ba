#include "drive/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace digihead {
namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "read error");
  return parse(ss.str(), path.string());
}

CsvTable CsvTable::parse(const std::string& textIn, const std::string& name) {
  CsvTable t;
  t.m_name = name;
  std::string_view text = textIn;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);

  int lineNo = 0;
  std::size_t pos = 0;
  bool haveHeader = false;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string line(text.substr(pos, nl - pos));
    ++lineNo;
    pos = nl + 1;
    if (trim(line).empty()) {
      if (nl == text.size()) break;
      continue;
    }
    if (line.find('"') != std::string::npos)
      throw InputError(name, "line " + std::to_string(lineNo), "quoted fields are not supported");
    auto cells = split(line);
    if (!haveHeader) {
      t.m_header = std::move(cells);
      haveHeader = true;
      for (const auto& h : t.m_header)
        if (h.empty()) throw InputError(name, "line " + std::to_string(lineNo), "empty column name in header");
    } else {
      if (cells.size() != t.m_header.size())
        throw InputError(name, "line " + std::to_string(lineNo),
                         "expected " + std::to_string(t.m_header.size()) + " cells, found " + std::to_string(cells.size()));
      t.m_rows.push_back(std::move(cells));
      t.m_lines.push_back(lineNo);
    }
    if (nl == text.size()) break;
  }
  if (!haveHeader) throw InputError(name, "", "empty file: a header line is required");
  return t;
}

int CsvTable::column(const std::string& n) const {
  for (std::size_t i = 0; i < m_header.size(); ++i)
    if (m_header[i] == n) return static_cast<int>(i);
  return -1;
}

int CsvTable::requireColumn(const std::string& n) const {
  const int c = column(n);
  if (c < 0) {
    std::string found;
    for (const auto& h : m_header) found += (found.empty() ? "" : ",") + h;
    throw InputError(m_name, "line 1 (header)", "missing column '" + n + "' (header is '" + found + "')");
  }
  return c;
}

double CsvTable::number(std::size_t r, int c) const {
  const std::string& s = cell(r, c);
  double v = 0;
  const auto* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || p != end || !std::isfinite(v))
    throw InputError(m_name, "line " + std::to_string(lineOf(r)) + ", column '" + m_header[static_cast<std::size_t>(c)] + "'",
                     "not a finite number: '" + s + "'");
  return v;
}

long long CsvTable::integer(std::size_t r, int c) const {
  const std::string& s = cell(r, c);
  long long v = 0;
  const auto* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || p != end)
    throw InputError(m_name, "line " + std::to_string(lineOf(r)) + ", column '" + m_header[static_cast<std::size_t>(c)] + "'",
                     "not an integer: '" + s + "'");
  return v;
}

}  // namespace digihead
