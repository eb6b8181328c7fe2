// The Engine: locations of runtime errors and procedure expansion; the
// semantics itself is in eval, wake, action, transition and initial_state.
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

// Where a too-deep recursion is reported: a call built at run time (p(N-1)
// with N bound) has no location of its own, so the procedure it calls
// names the place (STYLE.md rule 11).
support::Loc Engine::recursion_loc(T p) const {
  support::Loc l = ast::loc_of(p);
  if (l.known()) return l;
  if (p->is_atom() || p->is_compound())
    if (const domain::ProcDecl* pd = d_.proc(p->name, p->arity)) return pd->loc;
  return l;
}

namespace {
bool in_prelude(const support::Loc& l) {
  return l.known() && support::sources().get(l.file).name.rfind("<stdlib>/", 0) == 0;
}
}  // namespace

support::Loc Engine::locate(T at) const {
  const uint32_t occ = ctx_ ? ctx_->occ : 0;
  if (at && occ) {
    support::Loc l = ast::subterm_loc(occ, at);
    if (l.known()) return l;
  }
  if (at && at->occ) return ast::occurrence_loc(at->occ);
  support::Loc l = at ? ast::loc_of(at) : support::Loc{};
  if (occ && (!l.known() || in_prelude(l))) return ast::occurrence_loc(occ);  // built at run time
  return l;
}

void Engine::fail(T at, const std::string& msg) const { throw RuntimeError{locate(at), msg}; }

// ---------------------------------------------------------------- programs

T Engine::expand_call(T call) {
  auto it = call_cache_.find(call);
  if (it != call_cache_.end()) return it->second;
  const domain::ProcDecl* p = d_.proc(call->name, call->arity);
  if (!p) fail(call, "undefined procedure or action '" + domain::sig_text(call->name, call->arity) + "'");
  std::vector<ast::Binding> b;
  for (uint32_t i = 0; i < call->arity; ++i) b.push_back({p->params[i], call->arg(i)});
  if (p->from_stdlib && call->is_compound()) {
    // A prelude procedure (waitTime): its statements are located at the
    // user's call, so a mistake in its arguments points there.
    support::Loc site = locate(call);
    if (site.known() && !in_prelude(site)) {
      auto key = std::make_pair(call, ctx_);
      auto pit = prelude_cache_.find(key);
      if (pit != prelude_cache_.end()) return pit->second;
      T body = ast::relocate(ast::subst(p->body, b), ast::site_occurrence(site));
      prelude_cache_.emplace(key, body);
      return body;
    }
  }
  T body = ast::subst(p->body, b);
  call_cache_.emplace(call, body);
  return body;
}

const std::vector<T>& Engine::quantifier_instances(T f, const std::vector<T>& elems) {
  if (f == last_quant_) return *last_instances_;
  if (quant_cache_.size() >= 4096 && quant_depth_ == 0) quant_cache_.clear();
  auto [it, fresh] = quant_cache_.try_emplace(f);
  if (fresh) {
    const uint32_t var = f->arg(0)->arg(0)->name;
    for (T e : elems) it->second.push_back(ast::subst1(f->arg(1), var, e));
  }
  last_quant_ = f;
  last_instances_ = &it->second;  // (a node's value stays put)
  return it->second;
}

void Engine::prune_dead() {
  auto dead = [](const auto& kv) { return ast::gc::dead(kv.first) || ast::gc::dead(kv.second); };
  std::erase_if(call_cache_, dead);
  std::erase_if(foreach_cache_, dead);
  std::erase_if(quant_cache_, [](const auto& kv) {
    return ast::gc::dead(kv.first) || std::any_of(kv.second.begin(), kv.second.end(), [](T t) { return ast::gc::dead(t); });
  });
  last_quant_ = nullptr;
  std::erase_if(shift_cache_, [](const auto& kv) { return ast::gc::dead(kv.first.prog) || ast::gc::dead(kv.second); });
  std::erase_if(prelude_cache_, [](const auto& kv) {
    return ast::gc::dead(kv.first.first) || (kv.first.second && ast::gc::dead(kv.first.second)) ||
           ast::gc::dead(kv.second);
  });
}

}  // namespace pg::semantics
