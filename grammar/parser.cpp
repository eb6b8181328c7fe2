// The parser driver: the top `clause` rule (the only one with an on_error
// handler, as in Spirit's calc9) and parse_file / parse_term.
//
// Recovery: scan_clauses (lexer.cpp) splits the text into clause spans at end
// '.'s outside quotes, strings and comments; every span is parsed on its own,
// its first error is its only error, and parsing goes on with the next span.
#include <exception>
#include <string>

#include "grammar/parser_rules.hpp"
#include "support/utf8.hpp"

namespace pg::syntax {
namespace detail {
namespace {

// Text left after a complete term: "unexpected ')'" for a stray closer (or
// ',', '|', '.'), otherwise State::leftover_message.
struct end_parser : x3::parser<end_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;
  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, It const& last, Ctx const& ctx, RCtx&, Attr&) const {
    x3::skip_over(first, last, ctx);
    if (first == last) return true;
    const State& st = x3::get<state_tag>(ctx).get();
    char c = *first;
    if (c == ')' || c == ']' || c == ',' || c == '|' || c == '.')
      throw ParseError{st.loc(first, 1), std::string("unexpected '") + c + "'"};
    throw ParseError{st.loc(first, 1), st.leftover_message};
  }
};

struct clause_class {
  // Converts an expectation failure anywhere inside the clause into the
  // clause's error, located at the first non-blank character where the
  // expected thing was missing.
  template <typename It, typename Exception, typename Ctx>
  x3::error_handler_result on_error(It&, It const& last, Exception const& x,
                                    Ctx const& ctx) const {
    State& st = x3::get<state_tag>(ctx).get();
    const char* where = skip_blank(x.where(), last);
    st.set_error(st.loc(where, 1), "expected " + x.which());
    return x3::error_handler_result::fail;
  }
};

x3::rule<clause_class, SynTerm> const clause = "clause";

auto const set_result = [](auto& ctx) { x3::_val(ctx) = resolve(std::move(x3::_attr(ctx))).term; };

auto const clause_def = (term()[set_result] | expected("a term")) >> end_parser();

BOOST_SPIRIT_DEFINE(clause)

// Parses one span [b, e) into out; on failure records the error in st.
bool parse_span(State& st, const char* b, const char* e, SynTerm& out) {
  st.has_error = false;
  try {
    const char* first = b;
    bool ok = x3::phrase_parse(first, e, x3::with<state_tag>(std::ref(st))[clause],
                               skip_parser(), out);
    if (ok && !st.has_error) return true;
    if (!st.has_error) st.set_error(st.loc(first, 1), "syntax error");
  } catch (const ParseError& err) {
    st.set_error(err.loc, err.message);
  } catch (const x3::expectation_failure<const char*>& x) {
    st.set_error(st.loc(skip_blank(x.where(), e), 1), "expected " + x.which());
  } catch (const std::exception& x) {
    st.set_error(st.loc(b, 1), std::string("internal parser error: ") + x.what());
  }
  return false;
}

// Input must be text in UTF-8 (every name can reach JSON): false, with a
// located error at the first offending byte, when it is not.
bool check_text(const support::SourceFile& file, support::Diagnostics& diags) {
  size_t bad = support::invalid_utf8_at(file.text);
  if (bad == std::string::npos) return true;
  if (file.text[bad] == '\0')
    diags.error(file.loc_of(bad), "file is not text (contains a NUL byte)");
  else
    diags.error(file.loc_of(bad), "not valid UTF-8 (" + support::describe_byte(file.text, bad) + ")");
  return false;
}

// Skips a UTF-8 byte order mark.
const char* text_begin(const std::string& text) {
  const char* b = text.data();
  if (text.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xEF &&
      static_cast<unsigned char>(b[1]) == 0xBB && static_cast<unsigned char>(b[2]) == 0xBF)
    return b + 3;
  return b;
}

}  // namespace
}  // namespace detail

std::vector<SynTerm> parse_file(uint32_t file_id, support::Diagnostics& diags) {
  std::vector<SynTerm> clauses;
  try {
    const support::SourceFile& file = support::sources().get(file_id);
    detail::State st;
    st.file = &file;
    st.base = file.text.data();
    if (!detail::check_text(file, diags)) return clauses;
    const char* b = detail::text_begin(file.text);
    const char* e = file.text.data() + file.text.size();
    for (const detail::ClauseSpan& span : detail::scan_clauses(st, b, e, diags)) {
      if (span.failed) continue;
      SynTerm t;
      if (!detail::parse_span(st, span.begin, span.end, t)) {
        diags.error(st.error_loc, st.error_message);
        continue;
      }
      if (!span.terminated) {
        diags.error(st.loc(span.last_token_end, 1), "unterminated clause: missing '.' at the end");
        continue;
      }
      clauses.push_back(std::move(t));
    }
  } catch (const std::exception& x) {
    diags.error(support::Loc{}, std::string("internal parser error: ") + x.what());
  }
  return clauses;
}

bool parse_term(uint32_t file_id, SynTerm& out, support::Diagnostics& diags) {
  try {
    const support::SourceFile& file = support::sources().get(file_id);
    detail::State st;
    st.file = &file;
    st.base = file.text.data();
    st.leftover_message = "expected the end of the term";
    if (!detail::check_text(file, diags)) return false;
    const char* b = detail::text_begin(file.text);
    const char* e = file.text.data() + file.text.size();
    size_t before = diags.error_count();
    auto spans = detail::scan_clauses(st, b, e, diags);
    if (diags.error_count() != before) return false;
    if (spans.empty()) {
      diags.error(st.loc(detail::skip_blank(b, e), 1), "expected a term");
      return false;
    }
    if (spans.size() > 1) {
      diags.error(st.loc(spans[1].begin, 1), "expected the end of the term after '.'");
      return false;
    }
    if (!detail::parse_span(st, spans[0].begin, spans[0].end, out)) {
      diags.error(st.error_loc, st.error_message);
      return false;
    }
    return true;
  } catch (const std::exception& x) {
    diags.error(support::Loc{}, std::string("internal parser error: ") + x.what());
    return false;
  }
}

}  // namespace pg::syntax
