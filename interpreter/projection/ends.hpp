// What exact and naive projection share about a projection's ends: the
// outcome's tables of final, blocked and stuck configurations (merged by
// configuration) and of notes, and the statistics read at the end.
#pragma once
#include <chrono>
#include <unordered_map>
#include <vector>

#include "projection/exact.hpp"
#include "support/flat_map.hpp"

namespace pg::projection::detail {

// `rss`: whether to read the peak resident set (a file read: a projection
// nested in a caller's scope, one per class of initial situations, leaves it
// to the caller, which reads it once at the end).
inline void finish_stats(Stats& st, std::chrono::steady_clock::time_point t0, bool rss = true) {
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rss) st.peak_rss_kb = peak_rss_kb();
  st.terms = ast::interned_count();
  st.states = semantics::interned_states();
}

// The ends' indices by configuration: flat tables, no allocation per end
// (widgets 12: 531,441 finals, each a node of a std::unordered_map before).
using EndIndex = support::FlatMap<Config, size_t, ConfigHash>;

template <class W>
void add_stuck(std::vector<EndConfig<W>>& v, EndIndex& idx, const Config& c, const W& w) {
  Config k{c.prog, c.s, c.aux, 0};
  auto [e, fresh] = idx.emplace(k, v.size());
  if (fresh)
    v.push_back(EndConfig<W>{k, w, false, c.s->start});
  else
    v[e->second].w += w;
}

template <class W>
void add_note(std::vector<std::pair<uint32_t, W>>& v, std::unordered_map<uint32_t, size_t>& idx, uint32_t note,
              const W& w) {
  auto [it, fresh] = idx.emplace(note, v.size());
  if (fresh)
    v.push_back({note, w});
  else
    v[it->second].second += w;
}

template <class W>
void add_end(std::vector<EndMass<W>>& v, EndIndex& idx, const Config& c, const W& w) {
  Config k{nullptr, c.s, c.aux, 0};
  auto [e, fresh] = idx.emplace(k, v.size());
  if (fresh)
    v.push_back(EndMass<W>{c.s, c.aux, w});
  else
    v[e->second].w += w;
}

}  // namespace pg::projection::detail
