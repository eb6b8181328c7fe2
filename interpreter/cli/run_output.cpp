#include "cli/run_output.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "ast/printer.hpp"
#include "cli/json_number.hpp"
#include "support/format.hpp"

namespace pg::cli {

namespace {

nlohmann::ordered_json value_json(ast::T t) {
  if (t->is_num()) {
    return json_number(t->num);
  }
  if (t->op == ast::Op::True) return true;
  if (t->op == ast::Op::False) return false;
  if (t->op == ast::Op::Nil) return nullptr;
  if (t->is_atom()) return ast::sym_name(t->name);
  return ast::show(t);
}

nlohmann::ordered_json truth_json(const domain::Domain& d, semantics::State s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (auto& [k, v] : online::visible_fluents(d, s)) j[k] = value_json(v);
  return j;
}

std::string truth_text(const domain::Domain& d, semantics::State s) {
  std::string out;
  for (auto& [k, v] : online::visible_fluents(d, s)) out += (out.empty() ? "" : " ") + k + "=" + ast::show(v);
  return out;
}

nlohmann::ordered_json time_json(const support::Num& t) { return json_number(t); }

}  // namespace

void RunPrinter::start(const std::string& main, const std::string& file, const std::string& world, uint64_t seed,
                       semantics::State truth) {
  if (json_) {
    nlohmann::ordered_json j;
    j["t"] = truth ? time_json(truth->start) : nlohmann::ordered_json(0);
    j["event"] = "start";
    j["program"] = main;
    j["world"] = world;
    j["seed"] = seed;
    if (truth) j["truth"] = truth_json(d_, truth);
    out_ << j.dump() << "\n";
  } else {
    out_ << fmt::format("run of '{}' in {} (world {}, seed {})\n", main, file, world, seed);
    if (truth) out_ << "truth at t=" << truth->start.to_string() << ": " << truth_text(d_, truth) << "\n";
  }
  out_.flush();
}

namespace {

// The JSON of an action event without --watch, written directly when nlohmann's
// dump() would give exactly these bytes: an integer time and a string of
// printable ASCII that needs no escape. False: the general path.
bool plain_action_json(const online::Event& ev, std::string& out) {
  auto t = ev.t.as_int64();
  if (!t) return false;
  const std::string action = ast::show(ev.action);
  for (char ch : action)
    if (ch < 0x20 || ch > 0x7e || ch == '"' || ch == '\\') return false;
  for (char ch : ev.source)
    if (ch < 0x20 || ch > 0x7e || ch == '"' || ch == '\\') return false;
  out.clear();
  fmt::format_to(std::back_inserter(out), R"({{"t":{},"source":"{}","action":"{}"}})", *t, ev.source, action);
  out += '\n';
  return true;
}

}  // namespace

void RunPrinter::event(const online::Event& ev) {
  if (json_ && !watch_ && ev.source != "end" && ev.source != "choice" && ev.source != "print" &&
      plain_action_json(ev, line_)) {
    out_ << line_;
    done_event(false);
    return;
  }
  if (json_) {
    nlohmann::ordered_json j;
    j["t"] = time_json(ev.t);
    // Under --exact every number also as its fraction: a time that is not an integer, and the beliefs.
    const bool exact = support::exact_arithmetic();
    if (exact && !ev.t.is_integer()) j["t_exact"] = ev.t.fraction();
    if (ev.source == "end") {
      j["event"] = "end";
      j["status"] = ev.status;
      if (!ev.message.empty()) j["message"] = ev.message;
      if (ev.truth) j["truth"] = truth_json(d_, ev.truth);
    } else if (ev.source == "choice") {
      j["event"] = "choice";
      nlohmann::ordered_json opts = nlohmann::ordered_json::array();
      for (size_t i = 0; i < ev.options.size(); ++i) {
        nlohmann::ordered_json o;
        o["option"] = ev.options[i].first;
        o["value"] = json_number(ev.options[i].second);
        if (i < ev.options_exact.size()) o["exact"] = ev.options_exact[i];
        opts.push_back(o);
      }
      j["options"] = opts;
      j["choice"] = ev.chosen;
    } else if (ev.source == "print") {
      j["event"] = "print";
      j["text"] = ev.action->kind == ast::Kind::String ? ast::sym_name(ev.action->name) : ast::show(ev.action);
    } else {
      j["source"] = ev.source;
      j["action"] = ast::show(ev.action);
      if (watch_) {
        nlohmann::ordered_json b = nlohmann::ordered_json::object();
        for (auto& [k, v] : ev.bel) b[k] = json_number(v);
        j["bel"] = b;
        if (exact) {
          nlohmann::ordered_json x = nlohmann::ordered_json::object();
          for (auto& [k, v] : ev.bel_exact) x[k] = v;
          j["bel_exact"] = x;
        }
      }
    }
    out_ << j.dump() << "\n";
  } else {
    std::string t = "t=" + ev.t.to_string();
    if (ev.source == "end") {
      out_ << fmt::format("end at {}: {}{}\n", t, ev.status, ev.message.empty() ? "" : " (" + ev.message + ")");
      if (ev.truth) out_ << "truth: " << truth_text(d_, ev.truth) << "\n";
    } else if (ev.source == "choice") {
      std::string vals;
      for (size_t i = 0; i < ev.options.size(); ++i) {
        vals += fmt::format("  {}={}", ev.options[i].first, support::fmt_num(ev.options[i].second));
        if (i < ev.options_exact.size() && ev.options_exact[i] != support::fmt_num(ev.options[i].second))
          vals += " (" + ev.options_exact[i] + ")";
      }
      out_ << fmt::format("{:<8} {:<11} {:<26}{}\n", t, "choice", ev.chosen, vals);
    } else if (ev.source == "print") {
      out_ << fmt::format("{:<8} print       {}\n", t,
                          ev.action->kind == ast::Kind::String ? ast::sym_name(ev.action->name) : ast::show(ev.action));
    } else {
      std::string bel;
      for (size_t i = 0; i < ev.bel.size(); ++i) {
        bel += fmt::format("  bel({})={}", ev.bel[i].first, support::fmt_num(ev.bel[i].second));
        if (ev.bel_exact[i].second != support::fmt_num(ev.bel[i].second) && ev.bel_exact[i].second.find('/') != std::string::npos)
          bel += " (" + ev.bel_exact[i].second + ")";
      }
      out_ << fmt::format("{:<8} {:<11} {:<26}{}\n", t, ev.source, ast::show(ev.action), bel);
    }
  }
  done_event(ev.source == "end");
}

void RunPrinter::done_event(bool end) {
  if (flush_each_ || end) {
    flush();
    return;
  }
  auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ >= interval_) {
    out_.flush();
    last_flush_ = now;
  }
}

}  // namespace pg::cli
