// The X3 definition of the recursive `term` rule (included by term_rules.cpp
// only). Idiom of Spirit's example/x3 calc9: declared in parser_rules.hpp,
// defined here, instantiated in term_rules.cpp.
//
//   term     = operand >> *(infix >> (operand | expected "a term"))
//   operand  = +prefix >> (primary | expected "a term") | primary
//   primary  = functor( >> args > ')'          compound, f( / 'q q'( / -( / ?(
//            | '[' >> (']' | args > ']')        list, [] is the atom "[]"
//            | '(' >> (term | expected "a term") > ')'
//            | atom | variable | number | quoted atom | string
//   args     = arg >> *(',' >> arg),  arg = term | expected "an argument"
//
// Tokens are small hand-written primitive parsers (lexer.cpp) that carry
// their source location; semantic actions collect the operator expression
// flat into the rule's OpSeq (see resolve.cpp).
#pragma once
#include "grammar/parser_rules.hpp"

namespace pg::syntax::detail {

// A primitive parser around one of the lex_* functions of lexer.cpp.
template <typename Attr, const char* (*Lex)(const State&, const char*, const char*, Attr&)>
struct token_parser : x3::parser<token_parser<Attr, Lex>> {
  using attribute_type = Attr;
  static bool const has_attribute = true;

  template <typename Ctx, typename RCtx>
  bool parse(iterator_type& first, iterator_type const& last, Ctx const& ctx, RCtx&,
             Attr& attr) const {
    x3::skip_over(first, last, ctx);
    const State& st = x3::get<state_tag>(ctx).get();
    const char* end = Lex(st, first, last, attr);
    if (!end) return false;
    first = end;
    return true;
  }
};

using atom_tok = token_parser<SynTerm, lex_atom>;
using var_tok = token_parser<SynTerm, lex_var>;
using number_tok = token_parser<SynTerm, lex_number>;
using quoted_tok = token_parser<SynTerm, lex_quoted>;
using string_tok = token_parser<SynTerm, lex_string>;
using functor_tok = token_parser<SynTerm, lex_functor>;
using open_list_tok = token_parser<SynTerm, lex_open_list>;
using prefix_tok = token_parser<OpTok, lex_prefix>;
using infix_tok = token_parser<OpTok, lex_infix>;

namespace actions {
auto const operand = [](auto& ctx) { push_operand(x3::_val(ctx), std::move(x3::_attr(ctx))); };
auto const prefix = [](auto& ctx) { push_op(x3::_val(ctx), x3::_attr(ctx), true); };
auto const infix = [](auto& ctx) { push_op(x3::_val(ctx), x3::_attr(ctx), false); };
auto const arg = [](auto& ctx) { add_arg(x3::_val(ctx), std::move(x3::_attr(ctx))); };
auto const paren = [](auto& ctx) { add_paren(x3::_val(ctx), std::move(x3::_attr(ctx))); };
auto const empty_list = [](auto& ctx) { make_empty_list(x3::_val(ctx)); };
}  // namespace actions

term_type const term_rule = "a term";

auto const arg = term_rule[actions::arg] | expected("an argument");
auto const args = arg >> *(',' >> arg);

auto const compound = functor_tok()[actions::operand] >> args > ')';
auto const list = open_list_tok()[actions::operand] >>
                  (x3::lit(']')[actions::empty_list] | (args > ']'));
auto const paren = '(' >> (term_rule[actions::paren] | expected("a term")) > ')';

auto const primary = compound | list | paren | atom_tok()[actions::operand] |
                     var_tok()[actions::operand] | number_tok()[actions::operand] |
                     quoted_tok()[actions::operand] | string_tok()[actions::operand];

auto const operand =
    +prefix_tok()[actions::prefix] >> (primary | expected("a term")) | primary;

auto const term_rule_def = operand >> *(infix_tok()[actions::infix] >> (operand | expected("a term")));

BOOST_SPIRIT_DEFINE(term_rule)

}  // namespace pg::syntax::detail
