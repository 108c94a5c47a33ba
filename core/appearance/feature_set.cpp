#include "appearance/feature_set.h"

#include <algorithm>
#include <array>
#include <map>
#include <stdexcept>

namespace digihead {

namespace {

using C = FeatureColumn;
constexpr int kColumns = static_cast<int>(C::Count);

const std::array<std::string, kColumns>& columnNames() {
  static const std::array<std::string, kColumns> n{
      "L0",    "a0",    "b0",    "L2",     "a2",     "b2",     "L6",     "a6",    "b6",    "grey_std0", "grey_std2",
      "grad0", "grad2", "grad6", "x",      "y",      "prior",  "Lc",     "ac",    "bc",    "L1",        "a1",
      "b1",    "L_std0", "L_std1", "grad1", "gradx0", "grady0", "gradx2", "grady2"};
  return n;
}

const std::map<std::string, std::vector<C>>& words() {
  static const std::map<std::string, std::vector<C>> w{
      {"classic",
       {C::L0, C::A0, C::B0, C::L2, C::A2, C::B2, C::L6, C::A6, C::B6, C::GreyStd0, C::GreyStd2, C::Grad0, C::Grad2, C::Grad6,
        C::X, C::Y, C::Prior}},
      {"plain", {C::Lc, C::Ac, C::Bc, C::L0, C::A0, C::B0, C::L1, C::A1, C::B1, C::LStd0, C::LStd1, C::X, C::Y, C::Prior}},
      {"rich",  // full without position: the default (docs/appearance.md, ablation)
       {C::L0, C::A0, C::B0, C::L2, C::A2, C::B2, C::L6, C::A6, C::B6, C::GreyStd0, C::GreyStd2, C::Grad0, C::Grad2, C::Grad6,
        C::Prior, C::Lc, C::Ac, C::Bc, C::L1, C::A1, C::B1, C::LStd0, C::LStd1, C::Grad1, C::GradX0, C::GradY0, C::GradX2,
        C::GradY2}},
      {"colour", {C::L0, C::A0, C::B0}},
      {"colour_fine", {C::Lc, C::Ac, C::Bc, C::L1, C::A1, C::B1}},
      {"colour_wide", {C::L2, C::A2, C::B2, C::L6, C::A6, C::B6}},
      {"lstd", {C::LStd0, C::LStd1}},
      {"grey_std", {C::GreyStd0, C::GreyStd2}},
      {"texture", {C::Grad0, C::Grad1, C::Grad2, C::Grad6}},
      {"orientation", {C::GradX0, C::GradY0, C::GradX2, C::GradY2}},
      {"position", {C::X, C::Y}},
      {"prior", {C::Prior}},
  };
  return w;
}

std::vector<C> wordColumns(const std::string& word, const std::string& spec) {
  if (word == "full") {
    std::vector<C> all;
    for (int i = 0; i < kColumns; ++i) all.push_back(static_cast<C>(i));
    return all;
  }
  const auto it = words().find(word);
  if (it == words().end()) {
    std::string known;
    for (const std::string& k : FeatureSet::specWords()) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument("feature set '" + spec + "': unknown part '" + word + "' (known: " + known + ")");
  }
  return it->second;
}

}  // namespace

FeatureSet FeatureSet::classic() { return FeatureSet(words().at("classic")); }
FeatureSet FeatureSet::rich() { return FeatureSet(words().at("rich")); }

FeatureSet FeatureSet::parse(const std::string& spec) {
  std::vector<C> out;
  bool composed = false;
  std::size_t i = 0;
  char op = '+';
  while (i <= spec.size()) {
    const std::size_t j = spec.find_first_of("+-", i);
    const std::string word = spec.substr(i, j == std::string::npos ? std::string::npos : j - i);
    if (word.empty()) throw std::invalid_argument("feature set '" + spec + "': empty part");
    const std::vector<C> cols = wordColumns(word, spec);
    if (op == '+') {
      if (i > 0) composed = true;
      for (C c : cols)
        if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    } else {
      composed = true;
      out.erase(std::remove_if(out.begin(), out.end(), [&](C c) { return std::find(cols.begin(), cols.end(), c) != cols.end(); }),
                out.end());
    }
    if (j == std::string::npos) break;
    op = spec[j];
    i = j + 1;
  }
  if (out.empty()) throw std::invalid_argument("feature set '" + spec + "' has no column");
  if (composed) std::sort(out.begin(), out.end());
  return FeatureSet(out);
}

FeatureSet FeatureSet::fromNames(const std::vector<std::string>& names) {
  std::vector<C> out;
  for (const std::string& n : names) {
    const auto& all = columnNames();
    const auto it = std::find(all.begin(), all.end(), n);
    if (it == all.end()) throw std::invalid_argument("unknown feature column '" + n + "'");
    out.push_back(static_cast<C>(it - all.begin()));
  }
  return FeatureSet(out);
}

bool FeatureSet::contains(FeatureColumn c) const { return indexOf(c) >= 0; }

int FeatureSet::indexOf(FeatureColumn c) const {
  const auto it = std::find(m_columns.begin(), m_columns.end(), c);
  return it == m_columns.end() ? -1 : static_cast<int>(it - m_columns.begin());
}

std::vector<std::string> FeatureSet::names() const {
  std::vector<std::string> out;
  for (C c : m_columns) out.push_back(name(c));
  return out;
}

const std::string& FeatureSet::name(FeatureColumn c) { return columnNames().at(static_cast<std::size_t>(c)); }

std::vector<std::string> FeatureSet::specWords() {
  std::vector<std::string> out{"rich", "classic", "plain", "full"};
  for (const auto& [k, v] : words())
    if (k != "classic" && k != "plain" && k != "rich") out.push_back(k);
  return out;
}

}  // namespace digihead
