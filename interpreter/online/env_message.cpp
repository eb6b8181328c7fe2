#include "online/env_message.hpp"

#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "support/utf8.hpp"

namespace pg::online {

namespace {

using support::Num;

struct BadValue {
  std::string why;
};

// The refusal of an integer literal (its text) outside int64_t.
std::string range_refusal(std::string_view text) {
  return "the integer " + support::quote_prefix(text, 40) + " is out of range (" +
         (text.starts_with("-") ? "at least -9223372036854775808)" : "at most 9223372036854775807)");
}

// A number from the environment, or BadValue. A non-integer is the exact
// decimal nlohmann prints for it (the shortest text that reads back as the
// same double: "0.1" is 1/10), negative ones too.
Num json_number(const nlohmann::json& v) {
  if (v.is_number_unsigned()) {
    auto u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX)) throw BadValue{range_refusal(std::to_string(u))};
    return Num(static_cast<int64_t>(u));
  }
  if (v.is_number_integer()) return Num(v.get<int64_t>());
  double d = v.get<double>();
  if (!std::isfinite(d)) throw BadValue{"a number must be finite"};
  std::string text = v.dump();
  bool negative = text.starts_with("-");
  if (auto n = Num::parse(std::string_view(text).substr(negative ? 1 : 0))) return negative ? -*n : *n;
  return Num::inexact(d);
}

ast::T json_value_term(const nlohmann::json& v) {
  if (v.is_null()) return ast::names().t_nil;
  if (v.is_boolean()) return v.get<bool>() ? ast::names().t_true : ast::names().t_false;
  if (v.is_number()) return ast::number(json_number(v));
  if (v.is_string()) return ast::atom(v.get<std::string>());
  throw BadValue{"a value must be a string, number, boolean or null"};
}

// The first integer literal of JSON text `s` (outside strings) that does not
// fit 64 bits, or "": nlohmann would quietly read it as a double.
std::string wide_integer(std::string_view s) {
  for (size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '"') {
      for (++i; i < s.size() && s[i] != '"'; ++i)
        if (s[i] == '\\') ++i;
      continue;
    }
    if (c != '-' && !(c >= '0' && c <= '9')) continue;
    size_t b = i;
    if (s[i] == '-') ++i;
    size_t d = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    bool integral = i == s.size() || (s[i] != '.' && s[i] != 'e' && s[i] != 'E');
    std::string_view digits = s.substr(d, i - d);
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == '+' || s[i] == '-')) ++i;
    if (!integral || digits.empty()) continue;
    // Larger than 18446744073709551615 (unsigned) or below -9223372036854775808.
    std::string_view limit = s[b] == '-' ? "9223372036854775808" : "18446744073709551615";
    if (digits.size() > limit.size() || (digits.size() == limit.size() && digits > limit))
      return std::string(s.substr(b, i - b));
  }
  return "";
}

}  // namespace

EnvMessage parse_env_message(std::string_view line) {
  EnvMessage m;
  if (line.find_first_not_of(" \t\r") == std::string_view::npos) return m;
  m.kind = EnvMessage::Kind::Bad;
  size_t bad = support::invalid_utf8_at(line);
  if (bad != std::string_view::npos) {
    m.why = "not valid UTF-8 (" + support::describe_byte(line, bad) + " at column " + std::to_string(bad + 1) + ")";
    return m;
  }
  nlohmann::json j;
  std::string twice;  // a key of the message given twice (nlohmann keeps the last)
  std::set<std::string> keys;
  auto note_key = [&](int depth, nlohmann::json::parse_event_t ev, nlohmann::json& parsed) {
    if (depth == 1 && ev == nlohmann::json::parse_event_t::key && twice.empty() &&
        !keys.insert(parsed.get<std::string>()).second)
      twice = parsed.get<std::string>();
    return true;
  };
  try {
    j = nlohmann::json::parse(line, note_key);
    std::string wide = wide_integer(line);
    if (!wide.empty()) {
      m.why = range_refusal(wide);
      return m;
    }
    if (!twice.empty()) {
      m.why = "the key \"" + support::quote_prefix(twice, 40) + "\" appears twice";
      return m;
    }
  } catch (const nlohmann::json::out_of_range&) {
    m.why = "a number is out of range";
    return m;
  } catch (const nlohmann::json::exception&) {
    m.why = "not valid JSON";
    return m;
  }
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) {
    m.why = "expected an object with a \"type\"";
    return m;
  }
  std::string type = j["type"].get<std::string>();
  try {
    if (type == "time") {
      if (!j.contains("t") || !j["t"].is_number()) {
        m.why = "a time message needs a number \"t\"";
        return m;
      }
      m.t = json_number(j["t"]);
      m.kind = EnvMessage::Kind::Time;
      return m;
    }
    if (type == "reply") {
      if (!j.contains("id") || !j.contains("value")) {
        m.why = "a reply message needs \"id\" and \"value\"";
        return m;
      }
      m.reply = ast::compound("reply", {json_value_term(j["id"]), json_value_term(j["value"])});
      m.kind = EnvMessage::Kind::Reply;
      return m;
    }
  } catch (const BadValue& b) {
    m.why = b.why;
    return m;
  }
  m.why = "unknown message type \"" + support::quote_prefix(type, 40) + "\" (expected \"reply\" or \"time\")";
  return m;
}

}  // namespace pg::online
