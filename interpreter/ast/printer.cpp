#include "ast/printer.hpp"

#include <cctype>

namespace pg::ast {
namespace {

enum class Fix { XFY, YFX, XFX, FY };
struct OpInfo {
  int prio;
  Fix fix;
};

bool op_info(T t, OpInfo& info) {
  if (t->kind != Kind::Compound) return false;
  const std::string& s = sym_name(t->name);
  if (t->arity == 2) {
    if (s == "<=>") return info = {880, Fix::XFY}, true;
    if (s == "=>") return info = {870, Fix::XFY}, true;
    if (s == "v") return info = {850, Fix::XFY}, true;
    if (s == "&") return info = {800, Fix::XFY}, true;
    if (s == "=" || s == "\\=" || s == "!=" || s == "<" || s == "=<" || s == "<=" || s == ">" || s == ">=" || s == ":=")
      return info = {700, Fix::XFX}, true;
    if (s == ":") return info = {600, Fix::XFX}, true;
    if (s == "+" || s == "-") return info = {500, Fix::YFX}, true;
    if (s == "*" || s == "/") return info = {400, Fix::YFX}, true;
  }
  if (t->arity == 1 && s == "-") return info = {200, Fix::FY}, true;
  return false;
}

void put(std::string& out, T t, int max_prio);

void put_args(std::string& out, T t) {
  out += '(';
  for (uint32_t i = 0; i < t->arity; ++i) {
    if (i) out += ',';
    put(out, t->arg(i), 999);
  }
  out += ')';
}

void put(std::string& out, T t, int max_prio) {
  switch (t->kind) {
    case Kind::Number: {
      std::string s = t->num.to_string();
      if (s[0] == '-' && max_prio < 200) {
        out += '(' + s + ')';
      } else {
        out += s;
      }
      return;
    }
    case Kind::Var:
      out += sym_name(t->name);
      return;
    case Kind::String: {
      out += '"';
      for (char c : sym_name(t->name)) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n') {
          out += "\\n";
          continue;
        }
        out += c;
      }
      out += '"';
      return;
    }
    case Kind::Atom:
      out += quote_atom(sym_name(t->name));
      return;
    case Kind::Compound:
      break;
  }
  if (t->op == Op::Cons) {
    // Proper list?
    T u = t;
    while (u->op == Op::Cons) u = u->arg(1);
    if (u->op == Op::Nil) {
      out += '[';
      bool first = true;
      for (u = t; u->op == Op::Cons; u = u->arg(1)) {
        if (!first) out += ',';
        first = false;
        put(out, u->arg(0), 999);
      }
      out += ']';
      return;
    }
  }
  OpInfo info;
  if (op_info(t, info)) {
    bool paren = info.prio > max_prio;
    if (paren) out += '(';
    const std::string& s = sym_name(t->name);
    if (info.fix == Fix::FY) {
      out += '-';
      T a = t->arg(0);
      bool neg_child = (a->is_num() && a->num.sign() < 0) || (a->kind == Kind::Compound && a->arity == 1 && sym_name(a->name) == "-");
      if (neg_child) {
        out += '(';
        put(out, a, 1200);
        out += ')';
      } else {
        put(out, a, 200);
      }
    } else {
      int lp = info.fix == Fix::YFX ? info.prio : info.prio - 1;
      int rp = info.fix == Fix::XFY ? info.prio : info.prio - 1;
      put(out, t->arg(0), lp);
      if (s == "v") {
        out += " v ";
      } else {
        out += s;
      }
      T r = t->arg(1);
      std::string rs;
      put(rs, r, rp);
      if (!rs.empty() && rs[0] == '-' && (s == "-" || s == "+" || s == "*" || s == "/")) {
        out += '(' + rs + ')';
      } else {
        out += rs;
      }
    }
    if (paren) out += ')';
    return;
  }
  out += t->op == Op::Test ? std::string("?") : quote_atom(sym_name(t->name));
  put_args(out, t);
}

}  // namespace

std::string quote_atom(const std::string& s) {
  bool plain = !s.empty() && std::islower(static_cast<unsigned char>(s[0]));
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) plain = false;
  if (plain || s == "[]") return s;
  std::string out = "'";
  for (char c : s) {
    if (c == '\'' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "'";
}

std::string show(T t) {
  std::string out;
  put(out, t, 1200);
  return out;
}

}  // namespace pg::ast
