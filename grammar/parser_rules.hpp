// Private to grammar/: the pieces shared by the parser's translation units.
//
//   lexer.cpp       token lexers, white space / comments, the clause scanner,
//                   input_complete (hand-written, no Spirit)
//   resolve.cpp     operator-precedence resolution of a flat operand/operator
//                   sequence into a SynTerm tree (no Spirit)
//   term_def.hpp    the X3 definition of the recursive `term` rule
//   term_rules.cpp  instantiates `term` for iterator_type / context_type
//   parser.cpp      the top `clause` rule (with on_error) and the public driver
//
// How a file is parsed: the scanner (scan_clauses) splits the text into clause
// spans at end '.'s outside quotes, strings and comments, and checks what would
// be dangerous or confusing for X3: NUL bytes, unterminated quotes and block
// comments, bracket nesting deeper than kMaxDepth. Each clean span is then
// parsed by X3 on its own; the first error of a span is its only error, and
// parsing resumes with the next span.
//
// Inside X3 an operator expression is collected flat (prefix operators,
// operands, infix operators, in order: see OpSeq) and resolved by resolve(),
// iteratively, so neither long operator chains nor long lists recurse.
#pragma once
#include <boost/spirit/home/x3.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "grammar/parser.hpp"
#include "grammar/syntax.hpp"
#include "support/diagnostics.hpp"
#include "support/source.hpp"

namespace pg::syntax::detail {

namespace x3 = boost::spirit::x3;

using iterator_type = const char*;

// A syntax error found outside X3's expectation machinery (bad escape,
// operator priority clash, depth, stray ')' ...). Thrown from token lexers and
// semantic actions; caught by the driver. Never leaves parser.cpp.
struct ParseError {
  support::Loc loc;
  std::string message;
};

// Per-parse state, injected into the X3 context with x3::with<state_tag>.
struct State {
  const support::SourceFile* file = nullptr;
  const char* base = nullptr;  // file->text.data()
  support::Loc loc(const char* p, size_t len = 1) const {
    return file->loc_of(static_cast<size_t>(p - base), len);
  }
  // The first error of the current span wins (later ones are consequences).
  bool has_error = false;
  support::Loc error_loc;
  std::string error_message;
  void set_error(support::Loc l, std::string msg) {
    if (has_error) return;
    has_error = true;
    error_loc = l;
    error_message = std::move(msg);
  }
  // Message for text left over after a complete term.
  const char* leftover_message = "expected '.' at the end of the clause";
};
struct state_tag;

// ---- lexing (lexer.cpp) ------------------------------------------------------

// Skips white space, % comments and /* */ comments (an unterminated block
// comment runs to `e`; the scanner reports those before X3 sees them).
const char* skip_blank(const char* p, const char* e);

// Operators. pri/left/right are the priority and the maximal priorities of the
// left and right argument (Prolog-style: xfy = (p-1, p), yfx = (p, p-1),
// xfx = (p-1, p-1), fy = (-, p)).
struct OpInfo {
  const char* text;
  int pri;
  int left;
  int right;
  bool prefix;
};
extern const OpInfo kPrefixMinus;

// An operator token (infix or prefix) as X3 attribute.
struct OpTok {
  const OpInfo* op = nullptr;
  support::Loc loc;
};

// Token lexers: each tries to read one token at p (no leading blanks), and on
// success stores it and returns the end of the token; returns nullptr when
// there is no such token at p. May throw ParseError (bad escape, ':-').
const char* lex_atom(const State& st, const char* p, const char* e, SynTerm& out);
const char* lex_var(const State& st, const char* p, const char* e, SynTerm& out);
const char* lex_number(const State& st, const char* p, const char* e, SynTerm& out);
const char* lex_quoted(const State& st, const char* p, const char* e, SynTerm& out);
const char* lex_string(const State& st, const char* p, const char* e, SynTerm& out);
// A functor immediately followed by '(' (consumed): name, quoted atom, or a
// symbolic operator / '?'. out = Compound with no args yet.
const char* lex_functor(const State& st, const char* p, const char* e, SynTerm& out);
// '[' : out = List with no elements yet.
const char* lex_open_list(const State& st, const char* p, const char* e, SynTerm& out);
// Prefix '-' (not immediately followed by '(': then it is a functor).
const char* lex_prefix(const State& st, const char* p, const char* e, OpTok& out);
// Infix operator, longest match; 'v' only as a whole word.
const char* lex_infix(const State& st, const char* p, const char* e, OpTok& out);

// One clause as found by the scanner: [begin, end) excludes the end '.'.
struct ClauseSpan {
  const char* begin = nullptr;
  const char* end = nullptr;
  const char* last_token_end = nullptr;  // after the last non-blank character
  bool terminated = false;               // an end '.' follows
  bool failed = false;                   // the scanner reported an error for it
};

// Splits [b, e) into clause spans; reports scanner-level errors (one per
// span) to diags and marks those spans failed.
std::vector<ClauseSpan> scan_clauses(const State& st, const char* b, const char* e,
                                     support::Diagnostics& diags);

// ---- operator resolution (resolve.cpp) --------------------------------------

// One element of a flat operator expression.
struct Item {
  enum class Kind : uint8_t { Operand, Prefix, Infix };
  Kind kind = Kind::Operand;
  const OpInfo* op = nullptr;  // Prefix / Infix
  SynTerm term;                // Operand (a Compound/List gets args appended)
  support::Loc loc;            // operator location (Prefix / Infix)
  int depth = 0;               // nesting depth of `term` (0 for a leaf)
};

// The attribute of the `term` rule: prefix* operand (infix prefix* operand)*.
struct OpSeq {
  std::vector<Item> items;
};

struct Resolved {
  SynTerm term;
  int depth = 0;
};

// Builds the tree; throws ParseError on a priority clash or nesting deeper
// than kMaxDepth.
Resolved resolve(OpSeq&& seq);

// Semantic-action helpers (non-template, so term_def.hpp stays small).
void push_operand(OpSeq& seq, SynTerm&& t);
void push_op(OpSeq& seq, const OpTok& tok, bool prefix);
void add_arg(OpSeq& parent, OpSeq&& arg);      // resolve arg, append to items.back()
void add_paren(OpSeq& parent, OpSeq&& inner);  // resolve inner, push as operand
void make_empty_list(OpSeq& parent);           // items.back() List -> Atom "[]"

// ---- the X3 side --------------------------------------------------------------

// The skipper: white space and comments.
struct skip_parser : x3::parser<skip_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;
  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, It const& last, Ctx const&, RCtx&, Attr&) const {
    const char* p = skip_blank(first, last);
    if (p == first) return false;
    first = p;
    return true;
  }
};

using skipper_type = skip_parser;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type =
    x3::context<state_tag, std::reference_wrapper<State>, phrase_context_type>;

// A parser that always fails with expectation_failure("what"): written
// `x | expected{"an argument"}` where `x` failing means that thing is missing.
struct expected : x3::parser<expected> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;
  const char* what;
  constexpr explicit expected(const char* w) : what(w) {}
  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, It const& last, Ctx const& ctx, RCtx&, Attr&) const {
    It where = first;
    x3::skip_over(where, last, ctx);
    throw x3::expectation_failure<It>(where, what);
  }
};

// The recursive term rule (defined in term_def.hpp, instantiated in
// term_rules.cpp). Attribute: the flat sequence; callers resolve() it.
struct term_class;
using term_type = x3::rule<term_class, OpSeq>;
BOOST_SPIRIT_DECLARE(term_type)
term_type const& term();

}  // namespace pg::syntax::detail
