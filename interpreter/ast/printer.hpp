// The one canonical printer for terms: compact Prolog-like source form
// ("fl&er", "reg(fork)\=nil", "[a,b]", "send(fork,inspect)").
#pragma once
#include <string>

#include "ast/term.hpp"

namespace pg::ast {

// Prints `t` in source form that reads back as the same term.
std::string show(T t);
// Quotes an atom's text if it is not a plain lowercase identifier.
std::string quote_atom(const std::string& s);

}  // namespace pg::ast
