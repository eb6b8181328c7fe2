// Instantiates the recursive `term` rule (grammar/term_def.hpp) for the one
// iterator and context the driver (grammar/parser.cpp) uses.
#include "grammar/term_def.hpp"

namespace pg::syntax::detail {

BOOST_SPIRIT_INSTANTIATE(term_type, iterator_type, context_type)

term_type const& term() { return term_rule; }

}  // namespace pg::syntax::detail
