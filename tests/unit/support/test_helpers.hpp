// Shared helpers for the interpreter unit tests: build a domain from .pg text,
// parse a single term, find repository files.
#pragma once
#include "ast/occurrence.hpp"
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "ast/printer.hpp"
#include "ast/term.hpp"
#include "domain/domain.hpp"
#include "grammar/parser.hpp"
#include "semantics/engine.hpp"
#include "semantics/state.hpp"
#include "support/diagnostics.hpp"
#include "support/source.hpp"

namespace pgtest {

using pg::ast::T;
using pg::semantics::State;
using pg::support::Num;

// A loaded domain (stdlib + the given text) and an Engine over it.
struct World {
  pg::domain::Domain d;
  pg::support::Diagnostics diags;
  std::unique_ptr<pg::semantics::Engine> e;

  explicit World(const std::string& src, const std::string& name = "test.pg") {
    pg::domain::load_stdlib(d, diags);
    pg::domain::load_text(d, name, src, diags, {});
    pg::domain::finish(d);
    e = std::make_unique<pg::semantics::Engine>(d);
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  bool ok() const { return !diags.has_errors(); }
  std::string errors() const { return pg::support::render_all(diags, false); }
  // The body of procedure name/arity, without its source occurrences (so
  // that it compares equal to a term parsed with term()).
  T body(const std::string& name, uint32_t arity = 0) const {
    const pg::domain::ProcDecl* p = d.proc(pg::ast::sym(name), arity);
    REQUIRE(p != nullptr);
    return pg::ast::relocate(p->body, 0);
  }
  // The state with every fluent at its default and the clock at `t`.
  State s0(Num t = Num(0)) const { return pg::semantics::make_state(d, t, {}); }
  pg::semantics::Engine& eng() { return *e; }
};

// Parses one term (no domain needed) and lowers it to a core term.
inline T term(const std::string& text) {
  pg::support::Diagnostics diags;
  uint32_t id = pg::support::sources().add("term.pg", "", text);
  pg::syntax::SynTerm st;
  bool ok = pg::syntax::parse_term(id, st, diags);
  INFO("parsing '" << text << "': " << pg::support::render_all(diags, false));
  REQUIRE(ok);
  T t = pg::domain::lower(st, diags);
  REQUIRE_FALSE(diags.has_errors());
  return t;
}

// A repository file: tried relative to this source tree first, then to the cwd.
inline std::string repo_file(const std::string& rel) {
  namespace fs = std::filesystem;
  fs::path here = fs::path(__FILE__).parent_path();  // tests/unit/support
  fs::path candidates[] = {here / ".." / ".." / ".." / rel, fs::path(rel), fs::path("..") / rel,
                           fs::path("../..") / rel};
  for (auto& c : candidates)
    if (fs::exists(c)) return c.lexically_normal().string();
  return rel;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pgtest
