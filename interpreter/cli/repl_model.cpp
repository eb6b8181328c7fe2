#include "cli/repl_model.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "cli/repl_clauses.hpp"
#include "cli/repl_model_change.hpp"
#include "cli/repl_session.hpp"
#include "grammar/parser.hpp"
#include "projection/initial.hpp"

namespace pg::cli::repl {

using ast::Op;
using ast::T;
using support::Rational;
using syntax::SynTerm;

namespace {

// Makes `srcs` (whose model is m) the session's sources, prints `messages`
// and installs m (`why`: how it changes the model, empty when it does not).
void commit(Context& cx, std::shared_ptr<Model> m, std::vector<Source> srcs, const std::string& why,
            const std::vector<std::string>& messages) {
  cx.st.sources = std::move(srcs);
  for (auto& msg : messages) cx.out.message(msg);
  install_model(cx, std::move(m), why);
}

}  // namespace

bool read_file_source(const Output& out, const std::string& path, Source& src, support::Loc at) {
  std::error_code ec;
  if (path == "-") {
    out.error(at, "the REPL reads its input from standard input; '-' cannot be loaded");
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    out.error(at, "cannot read '" + path + "': is a directory");
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.error(at, "cannot read '" + path + "': " +
                      (std::filesystem::exists(path, ec) ? "permission denied" : "no such file"));
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  src = Source{support::sources().add(path, path, ss.str()), path, false, {}};
  return true;
}

std::shared_ptr<Model> build_model(const Output& out, const std::vector<Source>& srcs, size_t first_new,
                                   std::vector<std::string>& redefined,
                                   const std::map<std::string, syntax::SynTerm>& params) {
  auto m = std::make_shared<Model>();
  m->d = std::make_unique<domain::Domain>();
  m->d->param_overrides = params;
  support::Diagnostics diags;
  domain::load_stdlib(*m->d, diags);
  domain::LoadOptions opt;
  opt.allow_redefine = true;
  std::set<uint32_t> new_ids;
  for (size_t i = 0; i < srcs.size(); ++i) {
    const Source& src = srcs[i];
    auto cl = syntax::parse_file(src.id, diags);
    if (src.typed) {
      std::vector<SynTerm> keep;
      for (size_t k : src.pick)
        if (k < cl.size()) keep.push_back(std::move(cl[k]));
      cl = std::move(keep);
    }
    std::string dir = src.typed ? "" : std::filesystem::path(src.path).parent_path().string();
    domain::load_clauses(*m->d, std::move(cl), dir, diags, opt, i >= first_new ? &redefined : nullptr);
    if (i >= first_new) new_ids.insert(src.id);
  }
  domain::finish(*m->d);
  check::CheckOptions co;
  co.require_main = false;
  co.rp = check::CheckOptions::Rp::Off;  // the REPL's programs are checked when given (project, run)
  check::check_domain(*m->d, diags, co);
  support::Diagnostics shown;
  bool errors = diags.has_errors();
  for (auto& dg : diags.all())
    if ((errors && dg.severity != support::Severity::Warning) || first_new == 0 || new_ids.count(dg.loc.file))
      shown.add(dg.severity, dg.loc, dg.message);
  if (errors && first_new > 0 && first_new < srcs.size()) {
    bool in_new = false;
    for (auto& dg : diags.all())
      if (dg.severity == support::Severity::Error && new_ids.count(dg.loc.file)) in_new = true;
    if (!in_new) {
      // The new clauses are fine by themselves but break what was loaded before.
      const support::SourceFile& f = support::sources().get(srcs[first_new].id);
      size_t off = f.text.find_first_not_of(" \t\r\n");
      support::Diagnostics lead;
      lead.error(f.loc_of(off == std::string::npos ? 0 : off),
                 "with this input the domain has errors (below); it is left unchanged");
      out.diags(lead);
    }
  }
  out.diags(shown);
  if (errors) return nullptr;
  m->e = std::make_unique<semantics::Engine>(*m->d);
  auto init = projection::initial_situations(*m->e);
  if (init.error) {
    out.error(init.error->loc, init.error->message);
    return nullptr;
  }
  m->init = std::move(init.situations);
  m->ud = std::make_unique<belief::Updater<double>>(*m->e);
  m->ur = std::make_unique<belief::Updater<Rational>>(*m->e);
  m->b0d = m->ud->initial(m->init);
  m->b0r = m->ur->initial(m->init);
  return m;
}

bool require_formula(const Output& out, const domain::Domain& d, T f, support::Loc loc, const std::string& who) {
  if (check::is_formula(d, f)) return true;
  bool unknown = (f->is_atom() || f->is_compound()) && f->op == Op::User && !d.fluent(f->name, f->arity);
  out.error(loc, who + " needs a formula, but '" + ast::show(f) + "' is " +
                     (unknown ? "not a declared fluent" : "a value, not a formula"));
  return false;
}

bool apply_domain_change(Context& cx, std::vector<Source> srcs, size_t first_new, const std::vector<std::string>& what) {
  std::vector<std::string> redefined;
  auto m = build_model(cx.out, srcs, first_new, redefined, cx.params);
  if (!m) return false;
  // Whether the new files change the model: by their clauses.
  std::string why;
  for (size_t i = first_new; i < srcs.size() && why.empty(); ++i) {
    support::Diagnostics ignored;
    auto cl = syntax::parse_file(srcs[i].id, ignored);
    std::vector<const SynTerm*> ptrs;
    for (auto& c : cl) ptrs.push_back(&c);
    why = model_change(*cx.st.model->d, *m->d, ptrs);
  }
  std::vector<std::string> messages = what;
  for (auto& r : redefined) messages.push_back("redefined " + r);
  commit(cx, m, std::move(srcs), why, messages);
  return true;
}

bool add_declarations(Context& cx, uint32_t id, const std::vector<SynTerm>& cl, const std::vector<size_t>& pick) {
  std::vector<Source> srcs = cx.st.sources;
  srcs.push_back(Source{id, "", true, pick});
  std::vector<Declared> decls;
  std::vector<const SynTerm*> added;
  for (size_t k : pick) {
    decls.push_back(declared(cl[k], *clause_kind(cl[k])));
    added.push_back(&cl[k]);
  }
  mark_domain_redefinitions(decls, *cx.st.model->d);
  std::vector<std::string> redefined;
  auto m = build_model(cx.out, srcs, srcs.size() - 1, redefined, cx.params);
  if (!m) return false;
  std::string why = model_change(*cx.st.model->d, *m->d, added);
  std::vector<std::string> messages;
  for (auto& dc : decls) messages.push_back(declared_message(dc, redefined));
  commit(cx, m, std::move(srcs), why, messages);
  return true;
}

}  // namespace pg::cli::repl
