// send(fork, Name) starts the process Name declared by process/2 (the
// prelude's kernel); a constant Name that no process/2 declares starts
// nothing, and a plan waiting for its reply blocks. A warning at the send,
// naming the declared processes (and the closest one).
#include <algorithm>

#include "check/passes.hpp"
#include "check/syntax_util.hpp"
#include "domain/clause_kinds.hpp"
#include "support/suggest.hpp"

namespace pg::check {

using syntax::SynKind;
using syntax::SynTerm;

namespace {

void visit(const domain::Domain& d, const SynTerm& t, const std::vector<std::string>& known,
           support::Diagnostics& diags) {
  if (is_op(t, "send", 2) && t.args[0].kind == SynKind::Atom && t.args[0].name == "fork") {
    const SynTerm& x = t.args[1];
    if (x.kind == SynKind::Atom && !fluent_of(d, x) && !std::binary_search(known.begin(), known.end(), x.name)) {
      std::string list;
      for (size_t i = 0; i < known.size(); ++i)
        list += (i == 0 ? "" : i + 1 == known.size() ? " and " : ", ") + q(known[i]);
      diags.warning(x.loc, "send(fork, " + x.name + ") starts no process: no process/2 declares " + q(x.name) +
                               support::did_you_mean(x.name, known) +
                               (known.empty() ? std::string("; no process is declared")
                                              : "; the declared process" + std::string(known.size() == 1 ? " is " : "es are ") + list));
    }
  }
  for (auto& a : t.args) visit(d, a, known, diags);
}

}  // namespace

void check_fork_names_in(const domain::Domain& d, const SynTerm& program, support::Diagnostics& diags) {
  visit(d, program, process_names(d), diags);
}

void check_fork_names(const domain::Domain& d, support::Diagnostics& diags) {
  std::vector<std::string> known = process_names(d);
  for (auto& cl : d.clauses) {
    if (cl->kind != SynKind::Compound || from_stdlib(*cl)) continue;
    auto kind = domain::clause_kind(cl->name, cl->args.size());
    if (kind == domain::ClauseKind::Proc || kind == domain::ClauseKind::Process)
      visit(d, cl->args[1], known, diags);
    else if (kind == domain::ClauseKind::InitialBelief)
      visit(d, cl->args[0], known, diags);
  }
}

}  // namespace pg::check
