// Unit tests of ast/: interning, the canonical printer, substitution and folding.
#include <catch2/catch.hpp>

#include <vector>

#include "../support/test_helpers.hpp"
#include "ast/printer.hpp"
#include "ast/subst.hpp"
#include "ast/term.hpp"

using namespace pg::ast;
using pg::support::Num;
using pgtest::term;

namespace {
T a_() { return atom("a"); }
T b_() { return atom("b"); }
T c_() { return atom("c"); }
T num(int64_t n) { return number(Num(n)); }
T bin(const char* op, T x, T y) { return compound(op, {x, y}); }
}  // namespace

TEST_CASE("ast: equal terms are interned to the same pointer", "[ast][term]") {
  CHECK(atom("a") == atom("a"));
  CHECK(atom("a") != atom("b"));
  T f1 = compound("f", {atom("a"), number(Num(1))});
  T f2 = compound("f", {atom("a"), number(Num(1))});
  CHECK(f1 == f2);
  CHECK(compound("f", {atom("a")}) != compound("g", {atom("a")}));
  // Exact 1/2 and inexact 0.5 are different terms.
  CHECK(number(Num::ratio(1, 2)) == number(*Num::parse("0.5")));
  CHECK(number(Num::ratio(1, 2)) != number(Num::inexact(0.5)));
  CHECK(var(sym("X")) == var(sym("X")));
  CHECK(var(sym("X")) != atom("X"));
  // Parsed twice: same pointer.
  CHECK(term("send(fork, inspect)") == term("send(fork,inspect)"));
  CHECK(sym_name(sym("hello")) == "hello");
  CHECK(f1->ground);
  CHECK_FALSE(compound("f", {var(sym("X"))})->ground);
}

TEST_CASE("ast: a list is the cons chain ending in nil", "[ast][term]") {
  std::vector<T> el{a_(), b_()};
  T l = list(el);
  T chain = compound(".", {a_(), compound(".", {b_(), atom("nil")})});
  CHECK(l == chain);
  CHECK(l->op == Op::Cons);
  CHECK(list(std::vector<T>{}) == names().t_nil);
  std::vector<T> out;
  REQUIRE(list_elems(l, out));
  REQUIRE(out.size() == 2);
  CHECK(out[0] == a_());
  CHECK(out[1] == b_());
  out.clear();
  CHECK_FALSE(list_elems(compound(".", {a_(), b_()}), out));  // improper list
  // The parser gives the same term for [a,b] and for [] = nil.
  CHECK(term("[a, b]") == chain);
  CHECK(term("[]") == names().t_nil);
}

TEST_CASE("ast: printer gives compact source form", "[ast][printer]") {
  CHECK(show(bin("&", atom("fl"), atom("er"))) == "fl&er");
  CHECK(show(bin("\\=", compound("reg", {atom("fork")}), atom("nil"))) == "reg(fork)\\=nil");
  CHECK(show(bin("v", a_(), b_())) == "a v b");
  CHECK(show(list(std::vector<T>{a_(), b_()})) == "[a,b]");
  CHECK(show(compound("send", {atom("fork"), atom("inspect")})) == "send(fork,inspect)");
  // ?(F): '?' is not a plain atom (LANGUAGE.md section 1), so it prints quoted; it reads back.
  T test = term("?(reg(inspect) \\= nil)");
  CHECK(term(show(test)) == test);
  CHECK(show(test).find("(reg(inspect)\\=nil)") != std::string::npos);
  CHECK(show(term("0.3 : true")) == "0.3:true");
}

TEST_CASE("ast: printer parenthesises where precedence needs it", "[ast][printer]") {
  // & (800) binds tighter than v (850): (a v b)&c needs parentheses, a v b&c does not.
  CHECK(show(bin("&", bin("v", a_(), b_()), c_())) == "(a v b)&c");
  CHECK(show(bin("v", a_(), bin("&", b_(), c_()))) == "a v b&c");
  // Both are xfy: a&(b&c) prints flat, (a&b)&c needs parentheses.
  CHECK(show(bin("&", a_(), bin("&", b_(), c_()))) == "a&b&c");
  CHECK(show(bin("&", bin("&", a_(), b_()), c_())) == "(a&b)&c");
  // - is yfx: 1-(2-3) keeps its parentheses, (1-2)-3 prints as 1-2-3.
  CHECK(show(bin("-", num(1), bin("-", num(2), num(3)))) == "1-(2-3)");
  CHECK(show(bin("-", bin("-", num(1), num(2)), num(3))) == "1-2-3");
  // * binds tighter than +.
  CHECK(show(bin("*", bin("+", num(1), num(2)), num(3))) == "(1+2)*3");
  CHECK(show(bin("+", num(1), bin("*", num(2), num(3)))) == "1+2*3");
  // Comparison (xfx 700) under & needs none; & under a comparison argument needs them.
  CHECK(show(bin("&", bin(">=", atom("start"), num(10)), atom("fl"))) == "start>=10&fl");
  // Inside arguments (priority 999) no parentheses for operators below 999.
  CHECK(show(compound("neg", {bin("v", a_(), b_())})) == "neg(a v b)");
  // Round trip through the parser.
  for (const char* src : {"(a v b)&c", "1-(2-3)", "a v b&c", "(1+2)*3", "neg(fl&er)", "if(fl, [a, b], nil)"}) {
    T t = term(src);
    INFO(src << " printed as " << show(t));
    CHECK(term(show(t)) == t);
  }
}

TEST_CASE("ast: printer quotes atoms and handles negative numbers", "[ast][printer]") {
  CHECK(show(atom("Hello world")) == "'Hello world'");
  CHECK(show(atom("hello")) == "hello");
  CHECK(show(atom("Upper")) == "'Upper'");
  CHECK(show(atom("it's")) == "'it\\'s'");
  CHECK(quote_atom("$kernelDispatch") == "'$kernelDispatch'");
  CHECK(quote_atom("abc_1") == "abc_1");
  CHECK(show(compound("Hello world", {a_()})) == "'Hello world'(a)");
  CHECK(show(num(-2)) == "-2");
  CHECK(show(number(Num::ratio(-5, 2))) == "-2.5");
  CHECK(show(compound("f", {num(-2)})) == "f(-2)");
  // 1-(-2): a negative right operand of - is parenthesised (1--2 would not read back).
  CHECK(show(bin("-", num(1), num(-2))) == "1-(-2)");
  CHECK(show(bin("+", num(1), num(-2))) == "1+(-2)");
  // A negative left operand of * needs no parentheses: -2*3.
  CHECK(show(bin("*", num(-2), num(3))) == "-2*3");
  // Unary minus of a variable.
  CHECK(show(compound("-", {var(sym("X"))})) == "-X");
  // The parser reads -2 as the number -2.
  CHECK(term("-2") == num(-2));
  CHECK(term(show(bin("-", num(1), num(-2)))) == bin("-", num(1), num(-2)));
  CHECK(show(term("'Hello world'")) == "'Hello world'");
  CHECK(show(string("hi \"you\"")) == "\"hi \\\"you\\\"\"");
}

TEST_CASE("ast: substitution respects shadowing binders", "[ast][subst]") {
  Sym X = sym("X");
  T five = num(5);
  // let(X = 1, let(X = 2, X)): X is bound by the outer let, nothing is free: unchanged.
  T t1 = term("let(X = 1, let(X = 2, X))");
  CHECK(subst1(t1, X, five) == t1);
  // [X, let(X = 2, X)]: the free X becomes 5, the inner bound X stays.
  T t2 = term("[X, let(X = 2, X)]");
  CHECK(subst1(t2, X, five) == term("[5, let(X = 2, X)]"));
  // let(Y = X, let(X = 2, X + Y)): X in the binding expression is free, the inner X is bound.
  T t3 = term("let(Y = X, let(X = 2, X + Y))");
  CHECK(subst1(t3, X, five) == term("let(Y = 5, let(X = 2, X + Y))"));
  // let(X = X + 1, X): the expression is outside the binder's scope (and folds: 5+1 = 6).
  T t4 = term("let(X = X + 1, X)");
  CHECK(subst1(t4, X, five) == term("let(X = 6, X)"));
  // foreach, some, all shadow too.
  CHECK(subst1(term("foreach(X : [1, 2], a(X))"), X, five) == term("foreach(X : [1, 2], a(X))"));
  CHECK(subst1(term("some(X : d, p(X))"), X, five) == term("some(X : d, p(X))"));
  CHECK(subst1(term("all(X : d, p(X))"), X, five) == term("all(X : d, p(X))"));
  CHECK(subst1(term("some(X, btest(fl, X) & X > 0)"), X, five) == term("some(X, btest(fl, X) & X > 0)"));
  // Other variables inside a binder are substituted.
  Sym Y = sym("Y");
  CHECK(subst1(term("foreach(X : [1, 2], a(X, Y))"), Y, atom("b")) == term("foreach(X : [1, 2], a(X, b))"));
  // Two bindings at once.
  std::vector<Binding> bs{{X, num(1)}, {Y, num(2)}};
  CHECK(subst(term("f(X, Y, Z)"), bs) == term("f(1, 2, Z)"));
  // Ground terms are returned as they are.
  T g = term("f(a, b)");
  CHECK(subst1(g, X, five) == g);
}

TEST_CASE("ast: constant folding of arithmetic on numbers", "[ast][subst]") {
  // fold works on the top node: 1+2 = 3, 7-10 = -3, 2*0.5 = 1, 1/3 stays exact.
  CHECK(fold(bin("+", num(1), num(2))) == num(3));
  CHECK(fold(bin("-", num(7), num(10))) == num(-3));
  CHECK(fold(bin("*", num(2), term("0.5"))) == num(1));
  CHECK(fold(bin("/", num(1), num(3))) == number(Num::ratio(1, 3)));
  CHECK(fold(compound("-", {num(4)})) == num(-4));
  // Division by zero is not folded (left for the runtime error).
  T dz = bin("/", num(1), num(0));
  CHECK(fold(dz) == dz);
  // Non-numbers are not folded.
  T s = bin("+", atom("start"), num(1));
  CHECK(fold(s) == s);
  // Substitution folds as it rebuilds: (X + 1) * 2 with X := 2 gives 6;
  // start >= T + 10 with T := 5 gives start >= 15 (the body of waitTime(10) at time 5).
  Sym X = sym("X"), Tv = sym("T");
  CHECK(subst1(term("(X + 1) * 2"), X, num(2)) == num(6));
  CHECK(subst1(term("?(start >= T + 10)"), Tv, num(5)) == term("?(start >= 15)"));
  // 0.1 + 0.2 folds to exactly 0.3.
  CHECK(subst1(term("X + 0.2"), X, term("0.1")) == term("0.3"));
}

TEST_CASE("ast: a collection frees unmarked young terms and keeps marked ones", "[ast][gc]") {
  T old = compound("gc_old", {atom("gc_a")});
  REQUIRE(gc::open());
  CHECK_FALSE(gc::open());  // one scope at a time
  T keep = compound("gc_keep", {old, num(424242)});
  T drop = compound("gc_drop", {keep, num(434343)});
  T inner_kept = num(424242);
  size_t young = gc::young_count();
  CHECK(young >= 4);  // gc_keep, gc_drop and the two numbers
  size_t before = interned_count();
  gc::mark(keep);
  CHECK_FALSE(gc::dead(keep));
  CHECK_FALSE(gc::dead(inner_kept));  // marked through keep
  CHECK(gc::dead(drop));
  CHECK_FALSE(gc::dead(old));  // old terms are never dead
  uint64_t drop_id = drop->id;
  size_t freed = gc::sweep();
  CHECK(freed >= 2);  // gc_drop(..) and 434343
  CHECK(interned_count() == before - freed);
  // Survivors are still the interned representatives.
  CHECK(compound("gc_keep", {old, num(424242)}) == keep);
  CHECK(compound("gc_old", {atom("gc_a")}) == old);
  // A freed term, made again, is a new term with a new id (its slot may be reused).
  T again = compound("gc_drop", {keep, num(434343)});
  CHECK(again->id > drop_id);
  CHECK(again->arg(0) == keep);
  CHECK(again->arg(1)->num == Num(434343));
  CHECK(show(again) == "gc_drop(gc_keep(gc_old(gc_a),424242),434343)");
  gc::close();
  // After the scope, everything left is permanent.
  CHECK_FALSE(gc::is_open());
  CHECK_FALSE(gc::dead(again));
}
