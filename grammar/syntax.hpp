// The syntax tree of a .pg file: Prolog-style terms with source locations.
// Produced by the parser (grammar/parser.cpp); lowered to interned core terms
// by interpreter/domain. No Spirit types leak through this header.
#pragma once
#include <string>
#include <vector>

#include "support/source.hpp"

namespace pg::syntax {

enum class SynKind {
  Atom,      // name = atom text without quotes ('any text' -> any text)
  Var,       // name = variable name (X, _Foo, _)
  Number,    // name = literal text as written, unsigned: "10", "0.95", "1e-3"
  String,    // name = contents of "text" with escapes resolved
  Compound,  // name = functor (atom text or operator text), args = arguments
  List,      // args = elements of [t1, ..., tn]; [] is the Atom "[]"
};

// One term. Operators are Compound nodes named by their operator text:
// binary "<=>", "=>", "v", "&", "=", "\\=", "!=", "<", "=<", "<=", ">", ">=",
// ":=", ":", "+", "-", "*", "/"; unary minus is Compound "-" with one arg.
// `?(F)` is Compound "?" with one arg. Parentheses leave no node.
struct SynTerm {
  SynKind kind = SynKind::Atom;
  std::string name;
  std::vector<SynTerm> args;
  support::Loc loc;     // first character of the term (for operators: of the operator)
  bool quoted = false;  // Atom written in single quotes
};

}  // namespace pg::syntax
