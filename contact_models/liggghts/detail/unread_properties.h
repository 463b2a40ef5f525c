// Properties (fix property/global) that nothing read. LIGGGHTS ignores a property whose name
// no model or fix asks for, so a misspelt optional property (coefficientTwistingFriciton) runs
// silently with the default. Every lookup goes through Modify::find_fix_property, and
// cmake/patches/0005 records in each fix property/global whether a lookup found it; what is
// still unread at the setup of a run is read by nothing in that run. fix check/timestep/lsd
// reports these (with close matches among the names that are read and those of the lsd model).
// Setup-time only.
#ifndef WETDEM_UNREAD_PROPERTIES_H
#define WETDEM_UNREAD_PROPERTIES_H

#include <algorithm>
#include <cctype>
#include <cstring>
#include <string>
#include <vector>
#include "fix_property_global.h"
#include "modify.h"

namespace wetdem_liggghts {

// Optimal-string-alignment distance (insertions, deletions, substitutions, transpositions of
// neighbours), case-insensitive.
inline int edit_distance(const std::string &a, const std::string &b)
{
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  auto eq = [](char x, char y) { return std::tolower(x) == std::tolower(y); };
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      const int cost = eq(a[i - 1], b[j - 1]) ? 0 : 1;
      d[i][j] = std::min(std::min(d[i - 1][j] + 1, d[i][j - 1] + 1), d[i - 1][j - 1] + cost);
      if (i > 1 && j > 1 && eq(a[i - 1], b[j - 2]) && eq(a[i - 2], b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

// The names among `known` within a few edits of `name` (at most 2, or a fifth of its length),
// nearest first.
inline std::vector<std::string> close_matches(const std::string &name,
                                              const std::vector<std::string> &known)
{
  const int limit = std::max(2, static_cast<int>(name.size()) / 5);
  std::vector<std::pair<int, std::string>> hits;
  for (const std::string &k : known) {
    const int d = edit_distance(name, k);
    if (d <= limit && k != name) hits.push_back(std::make_pair(d, k));
  }
  std::sort(hits.begin(), hits.end());
  std::vector<std::string> out;
  for (const auto &h : hits)
    if (std::find(out.begin(), out.end(), h.second) == out.end()) out.push_back(h.second);
  return out;
}

struct PropertyNames {
  std::vector<std::string> unread;  // names of the fix property/global that nothing read
  std::vector<std::string> read;    // names of those that a lookup found
};

inline PropertyNames property_names(LAMMPS_NS::Modify *modify)
{
  PropertyNames p;
  for (int k = 0; k < modify->nfix; ++k) {
    if (std::strcmp(modify->fix[k]->style, "property/global") != 0) continue;
    LAMMPS_NS::FixPropertyGlobal *f = dynamic_cast<LAMMPS_NS::FixPropertyGlobal *>(modify->fix[k]);
    if (!f || !f->get_variable_name()) continue;
    (f->was_requested() ? p.read : p.unread).push_back(f->get_variable_name());
  }
  return p;
}

}  // namespace wetdem_liggghts

#endif
