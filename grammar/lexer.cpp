// Token lexers, white space, the clause scanner and input_complete.
// Plain C++ on purpose: these are the parts where exact, cheap control over
// characters matters (end '.', quotes, depth), and they keep the X3 TUs small.
#include <cstring>
#include <string>

#include "grammar/parser_rules.hpp"

namespace pg::syntax {
namespace detail {

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alnum(char c) { return is_lower(c) || is_upper(c) || is_digit(c) || c == '_'; }

// Operator table (see LANGUAGE.md §1). Infix operators only; prefix '-' apart.
constexpr OpInfo kInfix[] = {
    {"<=>", 880, 879, 880, false},  //
    {"=>", 870, 869, 870, false},   //
    {"v", 850, 849, 850, false},    //
    {"&", 800, 799, 800, false},    //
    {"=", 700, 699, 699, false},    //
    {"\\=", 700, 699, 699, false},  //
    {"!=", 700, 699, 699, false},   //
    {"<", 700, 699, 699, false},    //
    {"=<", 700, 699, 699, false},   //
    {"<=", 700, 699, 699, false},   //
    {">", 700, 699, 699, false},    //
    {">=", 700, 699, 699, false},   //
    {":=", 700, 699, 699, false},   //
    {":", 600, 599, 599, false},    //
    {"+", 500, 500, 499, false},    //
    {"-", 500, 500, 499, false},    //
    {"*", 400, 400, 399, false},    //
    {"/", 400, 400, 399, false},    //
};

// Longest symbolic infix operator at p (not 'v'), or nullptr.
const OpInfo* match_symbolic(const char* p, const char* e) {
  const OpInfo* best = nullptr;
  size_t best_len = 0;
  for (const OpInfo& op : kInfix) {
    size_t n = std::strlen(op.text);
    if (op.text[0] == 'v' || n <= best_len || static_cast<size_t>(e - p) < n) continue;
    if (std::memcmp(p, op.text, n) == 0) {
      best = &op;
      best_len = n;
    }
  }
  return best;
}

// End of a quoted item starting at p (*p is the quote q): returns the position
// after the closing quote, or nullptr when it is unterminated (a raw newline
// or the end of the text comes first; *stop is set to that position).
// A backslash escapes the next character; a doubled quote is one quote.
const char* quote_end(const char* p, const char* e, const char** stop) {
  char q = *p;
  const char* i = p + 1;
  while (i < e) {
    char c = *i;
    if (c == '\\') {
      if (i + 1 >= e || i[1] == '\n') {
        *stop = i + 1;
        return nullptr;
      }
      i += 2;
      continue;
    }
    if (c == q) {
      if (i + 1 < e && i[1] == q) {
        i += 2;
        continue;
      }
      return i + 1;
    }
    if (c == '\n') {
      *stop = i;
      return nullptr;
    }
    ++i;
  }
  *stop = e;
  return nullptr;
}

// Decodes the quoted item at p into out; returns the end or throws.
const char* decode_quoted(const State& st, const char* p, const char* e, std::string& out,
                          const char* unterminated_msg) {
  char q = *p;
  const char* i = p + 1;
  out.clear();
  while (i < e) {
    char c = *i;
    if (c == '\\') {
      if (i + 1 >= e || i[1] == '\n') break;
      char n = i[1];
      switch (n) {
        case 'n': out += '\n'; break;
        case 't': out += '\t'; break;
        case 'r': out += '\r'; break;
        case 'a': out += '\a'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'v': out += '\v'; break;
        case '0': out += '\0'; break;
        case 'e': out += '\x1b'; break;
        case 's': out += ' '; break;
        case '\\': case '\'': case '"': case '`': out += n; break;
        default: {
          std::string shown(1, n);
          if (static_cast<unsigned char>(n) < 0x20 || static_cast<unsigned char>(n) >= 0x7f)
            shown = "?";
          throw ParseError{st.loc(i, 2), "invalid escape sequence '\\" + shown + "'"};
        }
      }
      i += 2;
      continue;
    }
    if (c == q) {
      if (i + 1 < e && i[1] == q) {
        out += q;
        i += 2;
        continue;
      }
      return i + 1;
    }
    if (c == '\n') break;
    out += c;
    ++i;
  }
  throw ParseError{st.loc(p), unterminated_msg};
}

SynTerm make(SynKind k, std::string name, support::Loc loc) {
  SynTerm t;
  t.kind = k;
  t.name = std::move(name);
  t.loc = loc;
  return t;
}

}  // namespace

const OpInfo kPrefixMinus = {"-", 200, 0, 200, true};

const char* skip_blank(const char* p, const char* e) {
  while (p < e) {
    char c = *p;
    if (is_space(c)) {
      ++p;
    } else if (c == '%') {
      while (p < e && *p != '\n') ++p;
    } else if (c == '/' && p + 1 < e && p[1] == '*') {
      const char* i = p + 2;
      while (i + 1 < e && !(i[0] == '*' && i[1] == '/')) ++i;
      p = (i + 1 < e) ? i + 2 : e;
    } else {
      break;
    }
  }
  return p;
}

const char* lex_atom(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e || !is_lower(*p)) return nullptr;
  const char* i = p + 1;
  while (i < e && is_alnum(*i)) ++i;
  out = make(SynKind::Atom, std::string(p, i), st.loc(p, static_cast<size_t>(i - p)));
  return i;
}

const char* lex_var(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e || !(is_upper(*p) || *p == '_')) return nullptr;
  const char* i = p + 1;
  while (i < e && is_alnum(*i)) ++i;
  out = make(SynKind::Var, std::string(p, i), st.loc(p, static_cast<size_t>(i - p)));
  return i;
}

const char* lex_number(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e || !is_digit(*p)) return nullptr;
  const char* i = p;
  while (i < e && is_digit(*i)) ++i;
  if (i + 1 < e && *i == '.' && is_digit(i[1])) {
    i += 2;
    while (i < e && is_digit(*i)) ++i;
  }
  if (i < e && (*i == 'e' || *i == 'E')) {
    const char* j = i + 1;
    if (j < e && (*j == '+' || *j == '-')) ++j;
    if (j < e && is_digit(*j)) {
      while (j < e && is_digit(*j)) ++j;
      i = j;
    }
  }
  out = make(SynKind::Number, std::string(p, i), st.loc(p, static_cast<size_t>(i - p)));
  return i;
}

const char* lex_quoted(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e || *p != '\'') return nullptr;
  std::string text;
  const char* i = decode_quoted(st, p, e, text, "unterminated quoted atom");
  out = make(SynKind::Atom, std::move(text), st.loc(p, static_cast<size_t>(i - p)));
  out.quoted = true;
  return i;
}

const char* lex_string(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e || *p != '"') return nullptr;
  std::string text;
  const char* i = decode_quoted(st, p, e, text, "unterminated string");
  out = make(SynKind::String, std::move(text), st.loc(p, static_cast<size_t>(i - p)));
  return i;
}

const char* lex_functor(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e) return nullptr;
  const char* i = nullptr;
  if (is_lower(*p)) {
    i = lex_atom(st, p, e, out);
  } else if (*p == '\'') {
    // Only decode when it really is a functor: find the end cheaply first.
    const char* stop = nullptr;
    const char* q = quote_end(p, e, &stop);
    if (!q || q >= e || *q != '(') return nullptr;
    i = lex_quoted(st, p, e, out);
  } else if (*p == '?') {
    i = p + 1;
    out = make(SynKind::Atom, "?", st.loc(p, 1));
  } else if (const OpInfo* op = match_symbolic(p, e)) {
    size_t n = std::strlen(op->text);
    i = p + n;
    out = make(SynKind::Atom, op->text, st.loc(p, n));
  }
  if (!i || i >= e || *i != '(') return nullptr;
  out.kind = SynKind::Compound;
  out.quoted = false;
  return i + 1;
}

const char* lex_open_list(const State& st, const char* p, const char* e, SynTerm& out) {
  if (p >= e || *p != '[') return nullptr;
  out = make(SynKind::List, "", st.loc(p, 1));
  return p + 1;
}

const char* lex_prefix(const State& st, const char* p, const char* e, OpTok& out) {
  if (p >= e || *p != '-' || (p + 1 < e && p[1] == '(')) return nullptr;
  out.op = &kPrefixMinus;
  out.loc = st.loc(p, 1);
  return p + 1;
}

const char* lex_infix(const State& st, const char* p, const char* e, OpTok& out) {
  if (p >= e) return nullptr;
  if (*p == 'v') {
    if (p + 1 < e && is_alnum(p[1])) return nullptr;
    out.op = &kInfix[2];
    out.loc = st.loc(p, 1);
    return p + 1;
  }
  const OpInfo* op = match_symbolic(p, e);
  if (!op) return nullptr;
  size_t n = std::strlen(op->text);
  // `p :- q` would silently read as `p : -(q)`: refuse the Prolog neck.
  if (n == 1 && *p == ':' && p + 1 < e && p[1] == '-')
    throw ParseError{st.loc(p, 2), "unknown operator ':-' (pgolog clauses are single terms)"};
  out.op = op;
  out.loc = st.loc(p, n);
  return p + n;
}

// ---- the clause scanner --------------------------------------------------------

namespace {

bool is_end_dot(const char* p, const char* e) {
  return *p == '.' && (p + 1 == e || is_space(p[1]) || p[1] == '%');
}

}  // namespace

std::vector<ClauseSpan> scan_clauses(const State& st, const char* b, const char* e,
                                     support::Diagnostics& diags) {
  std::vector<ClauseSpan> out;
  const char* p = b;
  for (;;) {
    // Blanks between clauses.
    while (p < e) {
      if (is_space(*p)) {
        ++p;
      } else if (*p == '%') {
        while (p < e && *p != '\n') ++p;
      } else if (*p == '/' && p + 1 < e && p[1] == '*') {
        const char* s = p;
        p += 2;
        while (p + 1 < e && !(p[0] == '*' && p[1] == '/')) ++p;
        if (p + 1 >= e) {
          diags.error(st.loc(s, 2), "unterminated block comment");
          return out;
        }
        p += 2;
      } else {
        break;
      }
    }
    if (p >= e) return out;

    ClauseSpan span;
    span.begin = p;
    int depth = 0;
    auto fail = [&](support::Loc loc, std::string msg) {
      if (span.failed) return;
      span.failed = true;
      diags.error(loc, std::move(msg));
    };
    bool done = false;
    while (p < e && !done) {
      char c = *p;
      if (is_space(c)) {
        ++p;
      } else if (c == '%') {
        while (p < e && *p != '\n') ++p;
      } else if (c == '/' && p + 1 < e && p[1] == '*') {
        const char* s = p;
        p += 2;
        while (p + 1 < e && !(p[0] == '*' && p[1] == '/')) ++p;
        if (p + 1 >= e) {
          fail(st.loc(s, 2), "unterminated block comment");
          p = e;
        } else {
          p += 2;
        }
      } else if (c == '\'' || c == '"') {
        const char* stop = nullptr;
        const char* q = quote_end(p, e, &stop);
        if (q) {
          p = q;
          span.last_token_end = p;
        } else {
          fail(st.loc(p, 1), c == '\'' ? "unterminated quoted atom" : "unterminated string");
          span.last_token_end = stop;
          p = stop;  // resume after the line: the clause goes on to its end '.'
        }
      } else if (c == '(' || c == '[') {
        if (++depth > kMaxDepth)
          fail(st.loc(p, 1), "term nested too deeply (more than " + std::to_string(kMaxDepth) +
                                 " levels)");
        ++p;
        span.last_token_end = p;
      } else if (c == ')' || c == ']') {
        if (depth > 0) --depth;
        ++p;
        span.last_token_end = p;
      } else if (is_end_dot(p, e)) {
        span.end = p;
        span.terminated = true;
        ++p;
        done = true;
      } else {
        ++p;
        span.last_token_end = p;
      }
    }
    if (!done) span.end = e;
    if (!span.last_token_end) span.last_token_end = span.begin;
    out.push_back(span);
  }
}

}  // namespace detail

namespace {

// Scans [p, e) from state `st` (the completeness rule of input_complete).
void scan_input(InputScanner::State& st, const char* p, const char* e) {
  while (p < e) {
    if (st.in_comment) {
      while (p + 1 < e && !(p[0] == '*' && p[1] == '/')) ++p;
      if (p + 1 >= e) return;  // still inside the comment
      p += 2;
      st.in_comment = false;
      continue;
    }
    char c = *p;
    if (detail::is_space(c)) {
      ++p;
    } else if (c == '%') {
      while (p < e && *p != '\n') ++p;
    } else if (c == '/' && p + 1 < e && p[1] == '*') {
      p += 2;
      st.in_comment = true;
    } else if (c == '\'' || c == '"') {
      const char* stop = nullptr;
      const char* q = detail::quote_end(p, e, &stop);
      st.complete = false;
      if (!q && stop >= e) {  // still inside the quotes
        st.in_quote = true;
        return;
      }
      p = q ? q : stop;
    } else if (c == '(' || c == '[') {
      ++st.depth;
      ++p;
      st.complete = false;
    } else if (c == ')' || c == ']') {
      if (st.depth > 0) --st.depth;
      ++p;
      st.complete = false;
    } else if (detail::is_end_dot(p, e)) {
      // A '.' inside open brackets ("prob(0.") is taken as not yet complete.
      st.complete = st.depth == 0;
      ++p;
    } else {
      ++p;
      st.complete = false;
    }
  }
}

}  // namespace

void InputScanner::add(std::string_view text) {
  tail_.append(text);
  size_t nl = tail_.rfind('\n');
  if (nl == std::string::npos) return;
  // Quotes end at their line, so the state after a newline is final.
  scan_input(st_, tail_.data(), tail_.data() + nl + 1);
  tail_.erase(0, nl + 1);
}

bool InputScanner::complete() const {
  State st = st_;
  scan_input(st, tail_.data(), tail_.data() + tail_.size());
  return st.complete && !st.in_comment && !st.in_quote;
}

void InputScanner::clear() {
  st_ = State{};
  tail_.clear();
}

bool input_complete(std::string_view text) {
  InputScanner s;
  s.add(text);
  return s.complete();
}

}  // namespace pg::syntax
