// Unit tests of the .pg parser (grammar/parser.hpp).
#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <vector>

#include "grammar/parser.hpp"
#include "support/diagnostics.hpp"
#include "support/source.hpp"

using pg::support::Diagnostics;
using pg::syntax::SynKind;
using pg::syntax::SynTerm;

namespace {

// Canonical form: operators and compounds as name(args), lists as [a,b],
// quoted atoms in quotes, strings in double quotes.
std::string show(const SynTerm& t) {
  switch (t.kind) {
    case SynKind::Atom: return t.quoted ? "'" + t.name + "'" : t.name;
    case SynKind::Var:
    case SynKind::Number: return t.name;
    case SynKind::String: return "\"" + t.name + "\"";
    case SynKind::Compound:
    case SynKind::List: {
      std::string s = t.kind == SynKind::List ? "[" : t.name + "(";
      for (size_t i = 0; i < t.args.size(); ++i) {
        if (i) s += ",";
        s += show(t.args[i]);
      }
      return s + (t.kind == SynKind::List ? "]" : ")");
    }
  }
  return "?";
}

uint32_t add_source(const std::string& text) {
  return pg::support::sources().add("test.pg", "", text);
}

std::string errors_of(const Diagnostics& d) {
  std::string s;
  for (const auto& x : d.all()) {
    if (!s.empty()) s += "\n";
    s += std::to_string(x.loc.line) + ":" + std::to_string(x.loc.col) + ": " + x.message;
  }
  return s;
}

struct Parsed {
  std::vector<SynTerm> clauses;
  Diagnostics diags;
  std::string errors() const { return errors_of(diags); }
  std::string shown() const {
    std::string s;
    for (const auto& c : clauses) {
      if (!s.empty()) s += " ";
      s += show(c);
    }
    return s;
  }
};

Parsed parse(const std::string& text) {
  Parsed p;
  p.clauses = pg::syntax::parse_file(add_source(text), p.diags);
  return p;
}

// The single clause of `text` in canonical form, or its errors.
std::string one(const std::string& text) {
  Parsed p = parse(text);
  if (p.diags.has_errors()) return "ERROR " + p.errors();
  if (p.clauses.size() != 1) return "CLAUSES " + std::to_string(p.clauses.size());
  return show(p.clauses[0]);
}

// The errors of `text` ("line:col: message", one a line).
std::string errs(const std::string& text) { return parse(text).errors(); }

std::string term(const std::string& text) {
  Diagnostics d;
  SynTerm t;
  if (!pg::syntax::parse_term(add_source(text), t, d)) return "ERROR " + errors_of(d);
  return show(t);
}

}  // namespace

TEST_CASE("parser: atoms, variables, numbers, strings", "[grammar]") {
  CHECK(one("foo.") == "foo");
  CHECK(one("fooBar_1.") == "fooBar_1");
  CHECK(one("X.") == "X");
  CHECK(one("_.") == "_");
  CHECK(one("_Foo1.") == "_Foo1");
  CHECK(one("10.") == "10");
  CHECK(one("0.95.") == "0.95");
  CHECK(one("1e-3.") == "1e-3");
  CHECK(one("2.5E+4.") == "2.5E+4");
  CHECK(one("f(0.7).") == "f(0.7)");
  CHECK(one("\"text\".") == "\"text\"");
  CHECK(one("\"a\\\"b\\n\".") == "\"a\"b\n\"");
  CHECK(one("var.") == "var");
  CHECK(one("v1.") == "v1");
  CHECK(one("v.") == "v");

  Parsed p = parse("0.7.");
  REQUIRE(p.clauses.size() == 1);
  CHECK(p.clauses[0].kind == SynKind::Number);
  CHECK(p.clauses[0].name == "0.7");
}

TEST_CASE("parser: quoted atoms", "[grammar]") {
  Parsed p = parse("'any text'.");
  REQUIRE(p.clauses.size() == 1);
  CHECK(p.clauses[0].kind == SynKind::Atom);
  CHECK(p.clauses[0].quoted);
  CHECK(p.clauses[0].name == "any text");
  CHECK(one("'it\\'s'.") == "'it's'");
  CHECK(one("'it''s'.") == "'it's'");
  CHECK(one("'a\\nb'.") == "'a\nb'");
  CHECK(one("'back\\\\slash'.") == "'back\\slash'");
  CHECK(one("'a. b'.") == "'a. b'");
  CHECK(one("'%not a comment'.") == "'%not a comment'");
  CHECK(one("include('other.pg').") == "include('other.pg')");
  CHECK(one("'My Functor'(a, b).") == "My Functor(a,b)");
  CHECK(errs("'\xff\xfe'.") == "1:2: not valid UTF-8 (byte 0xFF)");  // rejected: names reach JSON
  CHECK(errs("x('a\\qb').") == "1:5: invalid escape sequence '\\q'");
}

TEST_CASE("parser: compounds, lists, parentheses, tests", "[grammar]") {
  CHECK(one("f(a, B, 1).") == "f(a,B,1)");
  CHECK(one("f(g(h(x))).") == "f(g(h(x)))");
  CHECK(one("[a, b, c].") == "[a,b,c]");
  CHECK(one("[[a], [], [b, [c]]].") == "[[a],[],[b,[c]]]");
  Parsed p = parse("[].");
  REQUIRE(p.clauses.size() == 1);
  CHECK(p.clauses[0].kind == SynKind::Atom);
  CHECK(p.clauses[0].name == "[]");
  CHECK(one("[ ].") == "[]");
  CHECK(one("((a)).") == "a");
  CHECK(one("?(start >= 3).") == "?(>=(start,3))");
  CHECK(one("proc(waitTime(N), let(T = start, ?(start >= T + N))).") ==
        "proc(waitTime(N),let(=(T,start),?(>=(start,+(T,N)))))");
  CHECK(one("v(a, b).") == "v(a,b)");
  CHECK(one("=(X, Y).") == "=(X,Y)");
  CHECK(one("a(\n  b, % comment\n  c /* block */).") == "a(b,c)");
}

TEST_CASE("parser: operator precedence and associativity", "[grammar]") {
  CHECK(one("a & b v c.") == "v(&(a,b),c)");
  CHECK(one("a v b & c.") == "v(a,&(b,c))");
  CHECK(one("a v b v c.") == "v(a,v(b,c))");
  CHECK(one("a & b & c.") == "&(a,&(b,c))");
  CHECK(one("a => b => c.") == "=>(a,=>(b,c))");
  CHECK(one("a <=> b => c.") == "<=>(a,=>(b,c))");
  CHECK(one("a => b <=> c.") == "<=>(=>(a,b),c)");
  CHECK(one("1 - 2 - 3.") == "-(-(1,2),3)");
  CHECK(one("8 / 4 / 2.") == "/(/(8,4),2)");
  CHECK(one("x = 1 + 2 * 3.") == "=(x,+(1,*(2,3)))");
  CHECK(one("(1 + 2) * 3.") == "*(+(1,2),3)");
  CHECK(one("- 2 * 3.") == "*(-(2),3)");
  CHECK(one("-2.") == "-(2)");
  CHECK(one("- - a.") == "-(-(a))");
  CHECK(one("-(X).") == "-(X)");
  CHECK(one("- X.") == "-(X)");
  CHECK(one("-(1, 2).") == "-(1,2)");
  CHECK(one("2 - 1.") == "-(2,1)");
  CHECK(one("2-1.") == "-(2,1)");
  CHECK(one("x-1.") == "-(x,1)");
  CHECK(one("2 * -3.") == "*(2,-(3))");
  CHECK(one("a - -1.") == "-(a,-(1))");
  CHECK(one("X = -1.") == "=(X,-(1))");
  CHECK(one("reg(fork) \\= nil.") == "\\=(reg(fork),nil)");
  CHECK(one("a != b.") == "!=(a,b)");
  CHECK(one("0.3 : true.") == ":(0.3,true)");
  CHECK(one("X : widget.") == ":(X,widget)");
  CHECK(one("a = b : c.") == "=(a,:(b,c))");
  CHECK(one("[pa := true, battery := battery - 1].") ==
        "[:=(pa,true),:=(battery,-(battery,1))]");
  CHECK(one("some(P, btest(fl, P) & neg(P = 1 v P =< 0.001)).") ==
        "some(P,&(btest(fl,P),neg(v(=(P,1),=<(P,0.001)))))");
  CHECK(one("initially(fl, [0.3 : true, 0.7 : false]).") ==
        "initially(fl,[:(0.3,true),:(0.7,false)])");
  CHECK(one("a & b => c v d.") == "=>(&(a,b),v(c,d))");
  CHECK(one("x < 1 & y >= 2.") == "&(<(x,1),>=(y,2))");
  CHECK(one("a v(b).") == "v(a,b)");
}

TEST_CASE("parser: longest match of symbolic operators", "[grammar]") {
  CHECK(one("a =< b.") == "=<(a,b)");
  CHECK(one("a=<b.") == "=<(a,b)");
  CHECK(one("a <= b.") == "<=(a,b)");
  CHECK(one("a<=b.") == "<=(a,b)");
  CHECK(one("a <=> b.") == "<=>(a,b)");
  CHECK(one("a<=>b.") == "<=>(a,b)");
  CHECK(one("a=>b.") == "=>(a,b)");
  CHECK(one("a:=b.") == ":=(a,b)");
  CHECK(one("a:b.") == ":(a,b)");
  CHECK(one("a>=b.") == ">=(a,b)");
  CHECK(one("a\\=b.") == "\\=(a,b)");
  CHECK(one("a=-1.") == "=(a,-(1))");
  CHECK(one("a vb.") == "ERROR 1:3: expected '.' at the end of the clause");
}

TEST_CASE("parser: locations", "[grammar]") {
  Parsed p = parse("% header\n  foo(Bar, 'q x') & 12.5.\n");
  REQUIRE(p.clauses.size() == 1);
  const SynTerm& conj = p.clauses[0];
  CHECK(conj.name == "&");
  CHECK(conj.loc.line == 2);
  CHECK(conj.loc.col == 19);
  CHECK(conj.loc.len == 1);
  const SynTerm& foo = conj.args[0];
  CHECK(foo.loc.line == 2);
  CHECK(foo.loc.col == 3);
  CHECK(foo.loc.len == 3);
  CHECK(foo.args[0].loc.col == 7);
  CHECK(foo.args[0].loc.len == 3);
  CHECK(foo.args[1].loc.col == 12);
  CHECK(foo.args[1].loc.len == 5);
  CHECK(conj.args[1].loc.col == 21);
  CHECK(conj.args[1].loc.len == 4);

  Parsed q = parse("x(a) :=\n [b].");
  REQUIRE(q.clauses.size() == 1);
  CHECK(q.clauses[0].loc.col == 6);
  CHECK(q.clauses[0].loc.len == 2);
  CHECK(q.clauses[0].args[1].kind == SynKind::List);
  CHECK(q.clauses[0].args[1].loc.line == 2);
  CHECK(q.clauses[0].args[1].loc.col == 2);
}

TEST_CASE("parser: comments and clause ends", "[grammar]") {
  Parsed p = parse(
      "% a comment\n"
      "fluent(fl). % trailing\n"
      "/* block\n   comment. with dots. */\n"
      "fluent(pa).%no space\n"
      "x(0.7).");
  CHECK(p.errors() == "");
  CHECK(p.shown() == "fluent(fl) fluent(pa) x(0.7)");
  CHECK(parse("a. b.\tc.\r\nd.").shown() == "a b c d");
  CHECK(parse("").clauses.empty());
  CHECK(parse("  % only a comment\n").errors() == "");
}

TEST_CASE("parser: error messages and locations", "[grammar]") {
  CHECK(errs("foo(a, b.") == "1:9: expected ')'");
  CHECK(errs("foo(a, b\n  .") == "2:3: expected ')'");
  CHECK(errs("foo(a,).") == "1:7: expected an argument");
  CHECK(errs("foo().") == "1:5: expected an argument");
  CHECK(errs("foo(a b).") == "1:7: expected ')'");
  CHECK(errs("foo(a)).") == "1:7: unexpected ')'");
  CHECK(errs("[a, b.") == "1:6: expected ']'");
  CHECK(errs("[a | T].") == "1:4: expected ']'");
  CHECK(errs("(a + b.") == "1:7: expected ')'");
  CHECK(errs("a + .") == "1:5: expected a term");
  CHECK(errs("a +\n\n  * b.") == "3:3: expected a term");
  CHECK(errs("- .") == "1:3: expected a term");
  CHECK(errs("fluent(a) fluent(b).") == "1:11: expected '.' at the end of the clause");
  CHECK(errs("f (a).") == "1:3: expected '.' at the end of the clause");
  CHECK(errs(".") == "1:1: expected a term");
  CHECK(errs("x('abc).\ny.") == "1:3: unterminated quoted atom");
  CHECK(errs("x(\"abc).") == "1:3: unterminated string");
  CHECK(errs("a.\n/* open comment\nb.") == "2:1: unterminated block comment");
  CHECK(errs("fluent(a).\nfluent(b)") == "2:10: unterminated clause: missing '.' at the end");
  CHECK(errs("fluent(a).\nfluent(b)  % no end\n") ==
        "2:10: unterminated clause: missing '.' at the end");
  CHECK(errs("a = b = c.") == "1:7: operator priority clash: '=' cannot follow '=' without parentheses");
  CHECK(errs("a : b : c.") == "1:7: operator priority clash: ':' cannot follow ':' without parentheses");
  CHECK(errs("p :- q.") == "1:3: unknown operator ':-' (pgolog clauses are single terms)");
  CHECK(errs("foo(@).") == "1:5: expected an argument");
  CHECK(errs("a.b.") == "1:2: unexpected '.'");
  CHECK(errs("a, b.") == "1:2: unexpected ','");
  CHECK(errs("[a,].") == "1:4: expected an argument");
  CHECK(errs("Foo(a).") == "1:4: expected '.' at the end of the clause");
  // Every diagnostic carries the file it came from.
  Parsed p = parse("x(.");
  REQUIRE(p.diags.all().size() == 1);
  CHECK(p.diags.all()[0].loc.known());
  CHECK(p.diags.all()[0].severity == pg::support::Severity::Error);
}

TEST_CASE("parser: recovery gives one error per broken clause", "[grammar]") {
  Parsed p = parse(
      "fluent(a).\n"
      "fluent(b, .\n"          // broken: expected an argument
      "action(c).\n"
      "poss(c, x = = y).\n"    // broken: expected a term
      "initially(a, true).\n");
  CHECK(p.errors() == "2:11: expected an argument\n4:13: expected a term");
  CHECK(p.shown() == "fluent(a) action(c) initially(a,true)");

  Parsed q = parse("a(.\nb('x. y').\nc)).\nd.");
  CHECK(q.errors() == "1:3: expected an argument\n3:2: unexpected ')'");
  CHECK(q.shown() == "b('x. y') d");

  // An unterminated quote ends at its line; the clause goes on to its end '.'.
  Parsed r = parse("a('oops).\nb.\nc.");
  CHECK(r.errors() == "1:3: unterminated quoted atom");
  CHECK(r.shown() == "c");
}

TEST_CASE("parser: robustness", "[grammar]") {
  SECTION("NUL byte") {
    Parsed p = parse(std::string("fluent(a).\n\0x.", 14));
    CHECK(p.errors() == "2:1: file is not text (contains a NUL byte)");  // located at the NUL
    CHECK(p.clauses.empty());
  }
  SECTION("depth limit, compounds") {
    auto t0 = std::chrono::steady_clock::now();
    std::string s;
    for (int i = 0; i < 10000; ++i) s += "f(";
    s += "x";
    for (int i = 0; i < 10000; ++i) s += ")";
    s += ".\nok.";
    Parsed p = parse(s);
    CHECK(p.errors() == "1:2002: term nested too deeply (more than 1000 levels)");
    CHECK(p.shown() == "ok");
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));
  }
  SECTION("depth limit, parentheses and brackets") {
    CHECK(errs(std::string(10000, '(') + "a.") ==
          "1:1001: term nested too deeply (more than 1000 levels)");
    CHECK(errs(std::string(1001, '[') + std::string(1001, ']') + ".") ==
          "1:1001: term nested too deeply (more than 1000 levels)");
  }
  SECTION("exactly the limit is fine") {
    std::string s;
    for (int i = 0; i < 1000; ++i) s += "f(";
    s += "x";
    for (int i = 0; i < 1000; ++i) s += ")";
    Parsed p = parse(s + ".");
    CHECK(p.errors() == "");
    CHECK(p.clauses.size() == 1);
    std::string l = std::string(1000, '(') + "a" + std::string(1000, ')');
    CHECK(one(l + ".") == "a");
  }
  SECTION("deep operator chains") {
    std::string s = "a";
    for (int i = 0; i < 5000; ++i) s += " & a";
    CHECK(errs(s + ".").find("term nested too deeply") != std::string::npos);
    CHECK(errs(std::string(5000, '-') + "a.").find("term nested too deeply") != std::string::npos);
    std::string ok = "a";
    for (int i = 0; i < 500; ++i) ok += " + a";
    CHECK(errs(ok + ".") == "");
  }
  SECTION("deep mixed nesting of compounds and operators") {
    std::string s;
    for (int i = 0; i < 600; ++i) s += "f(a & ";
    s += "x";
    for (int i = 0; i < 600; ++i) s += ")";
    CHECK(errs(s + ".").find("term nested too deeply (more than 1000 levels)") !=
          std::string::npos);
  }
  SECTION("random input never throws and always locates its errors") {
    const std::string alphabet = "abXY_19.'\"()[],&v=<>-+*/:%? \n\\e";
    uint32_t seed = 12345;
    for (int n = 0; n < 3000; ++n) {
      std::string s;
      int len = 1 + static_cast<int>(seed % 40);
      for (int i = 0; i < len; ++i) {
        seed = seed * 1103515245u + 12345u;
        s += alphabet[(seed >> 16) % alphabet.size()];
      }
      Parsed p = parse(s);
      for (const auto& d : p.diags.all()) {
        INFO(s);
        CHECK(d.loc.known());
        CHECK(d.loc.line >= 1);
        CHECK(!d.message.empty());
      }
      SynTerm t;
      Diagnostics d2;
      pg::syntax::parse_term(add_source(s), t, d2);
      (void)pg::syntax::input_complete(s);
    }
  }
  SECTION("flat list of 100,000 elements") {
    std::string s = "x([";
    for (int i = 0; i < 100000; ++i) {
      if (i) s += ", ";
      s += "e" + std::to_string(i);
    }
    s += "]).";
    Parsed p = parse(s);
    CHECK(p.errors() == "");
    REQUIRE(p.clauses.size() == 1);
    REQUIRE(p.clauses[0].args.size() == 1);
    CHECK(p.clauses[0].args[0].args.size() == 100000);
    CHECK(p.clauses[0].args[0].args.back().name == "e99999");
  }
  SECTION("byte order mark") { CHECK(one("\xEF\xBB\xBF" "foo.") == "foo"); }
}

TEST_CASE("parse_term", "[grammar]") {
  CHECK(term("fl & er") == "&(fl,er)");
  CHECK(term("fl & er.") == "&(fl,er)");
  CHECK(term("  prob(0.5, a)  ") == "prob(0.5,a)");
  CHECK(term("0.5") == "0.5");
  CHECK(term("a b") == "ERROR 1:3: expected the end of the term");
  CHECK(term("a. b") == "ERROR 1:4: expected the end of the term after '.'");
  CHECK(term("") == "ERROR 1:1: expected a term");
  CHECK(term("f(a") == "ERROR 1:4: expected ')'");
}

TEST_CASE("input_complete", "[grammar]") {
  using pg::syntax::input_complete;
  CHECK(input_complete("x is 0."));
  CHECK(input_complete("fluent(a).\n"));
  CHECK(input_complete("a. % comment"));
  CHECK(input_complete("a. /* c */ "));
  CHECK(input_complete("a. b."));
  CHECK_FALSE(input_complete("prob(0."));
  CHECK_FALSE(input_complete("p('a. b"));
  CHECK_FALSE(input_complete("p(\"a. b"));
  CHECK_FALSE(input_complete(""));
  CHECK_FALSE(input_complete("fluent(a)"));
  CHECK_FALSE(input_complete("x = 0.7"));
  CHECK_FALSE(input_complete("a. b"));
  CHECK_FALSE(input_complete("a. /* open"));
  CHECK_FALSE(input_complete("a % x."));
  CHECK_FALSE(input_complete("f(a,\n b"));
  CHECK(input_complete("f(a,\n b)."));
  CHECK(input_complete("'it''s'."));
}
