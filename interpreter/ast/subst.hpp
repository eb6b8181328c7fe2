// Substitution of values for variables (Golog-style, terms not evaluated),
// respecting binders (let, foreach, some, all shadow their variable), with
// constant folding of arithmetic on numbers.
#pragma once
#include <span>
#include <utility>

#include "ast/term.hpp"

namespace pg::ast {

using Binding = std::pair<Sym, T>;

// t with every free occurrence of each bound variable replaced.
T subst(T t, std::span<const Binding> b);
inline T subst1(T t, Sym v, T value) {
  Binding b{v, value};
  return subst(t, std::span<const Binding>(&b, 1));
}
// Folds arithmetic whose operands are all numbers (+ - * / and unary -).
T fold(T t);

}  // namespace pg::ast
