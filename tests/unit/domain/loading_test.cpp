// Unit tests of domain loading and lowering: declarations land in the
// domain's tables with their types and locations, lowering keeps the
// syntax's structure, redefinitions and unknown clauses are diagnosed.
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"

using namespace pg;
using pgtest::term;
using pgtest::World;

TEST_CASE("loading: fluents with their types, actions, procedures, processes, queries", "[domain][loading]") {
  World w("domain(room, [hall, lab]).\nfluent(loc, room).\nfluent(n, number).\nfluent(at(room)).\n"
          "observable(n).\naction(go(R), [loc := R]).\nproc(main, go(lab)).\nprocess(nav, main).\n"
          "query(there, loc = lab).\ninitially(loc, [0.5 : hall, 0.5 : lab]).");
  INFO(w.errors());
  REQUIRE(w.ok());
  const auto* loc = w.d.fluent(ast::sym("loc"), 0);
  REQUIRE(loc);
  CHECK(loc->type == domain::FluentType::Enum);
  CHECK(loc->values.size() == 2);
  CHECK_FALSE(loc->observable);
  CHECK(w.d.fluent(ast::sym("n"), 0)->type == domain::FluentType::Number);
  CHECK(w.d.fluent(ast::sym("n"), 0)->observable);
  CHECK(w.d.fluent(ast::sym("at"), 1)->type == domain::FluentType::Bool);
  const auto* go = w.d.action(ast::sym("go"), 1);
  REQUIRE(go);
  CHECK(go->effects == term("[loc := R]"));
  CHECK(go->loc.line == 6);
  CHECK(w.body("main") == term("go(lab)"));
  REQUIRE(w.d.processes.size() == 1);
  CHECK(w.d.processes[0].name == term("nav"));
  REQUIRE(w.d.queries.size() == 1);
  CHECK(w.d.queries[0].expr == term("loc = lab"));
  REQUIRE(w.d.inits.size() == 1);
  CHECK(w.d.inits[0].dist.size() == 2);
  CHECK(w.d.inits[0].dist[0].first == *support::Num::parse("0.5"));
}

TEST_CASE("loading: a duplicate procedure is an error with a note at the first one", "[domain][loading]") {
  World w("proc(p, nil).\nproc(p, nil).");
  REQUIRE(w.diags.all().size() == 2);
  CHECK(w.diags.all()[0].message == "duplicate definition of procedure 'p/0'");
  CHECK(w.diags.all()[0].loc.line == 2);
  CHECK(w.diags.all()[1].severity == support::Severity::Note);
  CHECK(w.diags.all()[1].loc.line == 1);
}

TEST_CASE("loading: a user procedure overrides the prelude's", "[domain][loading]") {
  World w("proc(waitTime(N), nil).");
  REQUIRE(w.ok());
  const auto* p = w.d.proc(ast::sym("waitTime"), 1);
  REQUIRE(p);
  CHECK_FALSE(p->from_stdlib);
}

TEST_CASE("lowering: the structure of the syntax, located at its first character", "[domain][lowering]") {
  support::Diagnostics diags;
  uint32_t id = support::sources().add("lower.pg", "", "[a, prob(0.5, b)]");
  syntax::SynTerm st;
  REQUIRE(syntax::parse_term(id, st, diags));
  ast::T t = domain::lower(st, diags);
  REQUIRE_FALSE(diags.has_errors());
  CHECK(t == term("[a, prob(0.5, b)]"));
  CHECK(t->op == ast::Op::Cons);
  CHECK(t->arg(1)->arg(0)->op == ast::Op::Prob);
}

TEST_CASE("loading: fluent() and default_value() by name and arity (one arity, several, redeclared, none)",
          "[domain][loading][fluent_names]") {
  domain::Domain d;
  auto decl = [&](const char* name, uint32_t arity, domain::FluentType ty) {
    domain::FluentDecl f;
    f.name = ast::sym(name);
    f.arity = arity;
    f.type = ty;
    d.declare_fluent(f);
  };
  decl("c", 0, domain::FluentType::Number);
  decl("p", 0, domain::FluentType::Bool);
  decl("p", 2, domain::FluentType::Number);  // a second arity of the same name
  decl("r", 1, domain::FluentType::Bool);
  decl("r", 1, domain::FluentType::Number);  // redeclared: the later type
  const ast::Names& n = ast::names();
  // By hand: c is a number (default 0), p a bool at arity 0 and a number at
  // arity 2, nothing at arity 1; r(X) a number; a constant is no fluent.
  CHECK(d.fluent(ast::sym("c"), 0));
  CHECK_FALSE(d.fluent(ast::sym("c"), 1));
  CHECK(d.default_value(term("c")) == term("0"));
  CHECK(d.default_value(term("c(a)")) == n.t_nil);
  CHECK(d.default_value(term("p")) == n.t_false);
  CHECK(d.default_value(term("p(a, b)")) == term("0"));
  CHECK_FALSE(d.fluent(ast::sym("p"), 1));
  CHECK(d.default_value(term("p(a)")) == n.t_nil);
  CHECK(d.fluent(ast::sym("r"), 1)->type == domain::FluentType::Number);
  CHECK(d.default_value(term("r(a)")) == term("0"));
  CHECK_FALSE(d.fluent(ast::sym("someConstantNobodyDeclared"), 0));
  CHECK(d.default_value(term("someConstantNobodyDeclared")) == n.t_nil);
  CHECK(d.fluent(ast::sym("start"), 0));  // the built-ins go the same way
  CHECK(d.default_value(term("start")) == term("0"));
}

TEST_CASE("loading: domain_elems gives a named domain's own elements, bool's two, a list's, nothing for an unknown name",
          "[domain][loading][domain_elems]") {
  World w("domain(room, [hall, lab, office]).\nfluent(loc, room).");
  INFO(w.errors());
  REQUIRE(w.ok());
  auto rooms = w.d.domain_elems(term("room"));
  REQUIRE(rooms);
  CHECK(*rooms == std::vector<ast::T>{term("hall"), term("lab"), term("office")});
  // A view of the declared vector (no copy per quantifier): two calls, one vector.
  CHECK(&*w.d.domain_elems(term("room")) == &*rooms);
  CHECK(*w.d.domain_elems(term("bool")) == std::vector<ast::T>{term("true"), term("false")});
  CHECK(*w.d.domain_elems(term("[a, b]")) == std::vector<ast::T>{term("a"), term("b")});
  CHECK(w.d.domain_elems(term("[]"))->empty());
  CHECK_FALSE(w.d.domain_elems(term("kitchen")));
}
