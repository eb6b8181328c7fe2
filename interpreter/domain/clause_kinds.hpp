// The kinds of clause a domain file may hold (LANGUAGE.md §2), with their
// names and arities: one table for the loader, the checker and the REPL.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pg::domain {

enum class ClauseKind {
  Domain,         // domain(Name, [Elements])
  Fluent,         // fluent(Head) or fluent(Head, Type)
  Observable,     // observable(Fluent)
  Action,         // action(Head) or action(Head, Effects)
  Poss,           // poss(Action, Condition)
  Initially,      // initially(Fluent, Value or Distribution)
  InitialBelief,  // initial_belief(Program)
  Proc,           // proc(Head, Body)
  Process,        // process(Name, Model)
  Query,          // query(Name, Expression)
  Param,          // param(Name, Default)
  Include,        // include('file.pg')
};

struct ClauseKindInfo {
  ClauseKind kind;
  std::string_view name;
  uint32_t min_arity, max_arity;
  // Whether the first argument names what the clause declares (so it is not
  // a value: parameters are not substituted there).
  bool names_first;
};

// Every clause kind, in the order the loader's messages list them.
inline constexpr std::array<ClauseKindInfo, 12> kClauseKinds = {{
    {ClauseKind::Domain, "domain", 2, 2, true},
    {ClauseKind::Fluent, "fluent", 1, 2, true},
    {ClauseKind::Observable, "observable", 1, 1, true},
    {ClauseKind::Action, "action", 1, 2, true},
    {ClauseKind::Poss, "poss", 2, 2, true},
    {ClauseKind::Initially, "initially", 2, 2, true},
    {ClauseKind::InitialBelief, "initial_belief", 1, 1, false},
    {ClauseKind::Proc, "proc", 2, 2, true},
    {ClauseKind::Process, "process", 2, 2, true},
    {ClauseKind::Query, "query", 2, 2, true},
    {ClauseKind::Param, "param", 2, 2, true},
    {ClauseKind::Include, "include", 1, 1, true},
}};

// The kind of a clause with this functor and arity, if it is one.
inline std::optional<ClauseKind> clause_kind(std::string_view name, size_t arity) {
  for (auto& k : kClauseKinds)
    if (k.name == name && arity >= k.min_arity && arity <= k.max_arity) return k.kind;
  return std::nullopt;
}

// The table entry of a kind.
inline const ClauseKindInfo& clause_kind_info(ClauseKind kind) {
  for (auto& k : kClauseKinds)
    if (k.kind == kind) return k;
  return kClauseKinds[0];  // unreachable: every kind is in the table
}

// "domain, fluent, ..., param or include": the list for messages.
inline std::string clause_kind_list() {
  std::string s;
  for (size_t i = 0; i < kClauseKinds.size(); ++i)
    s += std::string(i == 0 ? "" : i + 1 == kClauseKinds.size() ? " or " : ", ") + std::string(kClauseKinds[i].name);
  return s;
}

}  // namespace pg::domain
