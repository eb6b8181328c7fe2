#include "online/run.hpp"

#include <fcntl.h>
#include <poll.h>

#include <optional>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <type_traits>

#include "ast/printer.hpp"
#include "projection/closed_loop.hpp"
#include "projection/sampling.hpp"

namespace pg::online {

using projection::Config;
using projection::Resolution;
using semantics::RuntimeError;
using semantics::TurnKind;
using support::Rational;

namespace {

double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }

template <class W>
void fill_watch(belief::Updater<W>& u, belief::Belief<W> b, const RunOptions& opt, Event& ev) {
  for (auto& [text, f] : opt.watch) {
    W v = u.bel(b, f);
    ev.bel.push_back({text, support::to_double(v)});
    ev.bel_exact.push_back({text, support::exact_text(v)});
  }
}

projection::Limits solve_limits(const RunOptions& opt) {
  projection::Limits l;
  l.max_configs = opt.max_configs;
  return l;
}

// The choice event of decision `id`: every option's value and the option taken.
template <class W>
Event choice_event(projection::Solver<W>& sv, uint32_t id) {
  const auto& d = sv.decision(id);
  Event ev;
  ev.t = d.time;
  ev.source = "choice";
  ev.action = d.choice;
  for (size_t i = 0; i < d.labels.size(); ++i) {
    const W& v = sv.value_node(d.values[i]).value;
    ev.options.push_back({ast::show(d.labels[i]), support::to_double(v)});
    if constexpr (std::is_same_v<W, Rational>) ev.options_exact.push_back(support::exact_text(v));
  }
  ev.chosen = ast::show(d.labels[d.best]);
  return ev;
}

Num next_tick(const Num& now, const Num& dt) {
  // the least k*dt > now
  Num k = now / dt;
  double kd = std::floor(k.to_double()) + 1;
  Num t = Num(static_cast<int64_t>(kd)) * dt;
  while (t <= now) t = t + dt;
  return t;
}

}  // namespace

template <class W>
size_t draw_entry(belief::Belief<W> b, std::mt19937_64& g) {
  double r = uniform(g);
  for (size_t i = 0; i < b->entries.size(); ++i) {
    r -= support::to_double(b->entries[i].w);
    if (r < 0) return i;
  }
  return b->entries.size() - 1;
}

std::vector<std::pair<std::string, T>> visible_fluents(const domain::Domain& d, State s) {
  std::vector<std::pair<std::string, T>> out;
  for (auto& [k, f] : d.fluents) {
    if (f.builtin) continue;
    std::vector<std::vector<T>> doms;
    bool ok = true;
    for (T pd : f.param_domains) {
      auto el = d.domain_elems(pd);
      if (!el) {
        ok = false;
        break;
      }
      doms.push_back(*el);
    }
    if (!ok) continue;
    std::vector<size_t> idx(doms.size(), 0);
    for (;;) {
      T key;
      if (doms.empty()) {
        key = ast::atom(f.name);
      } else {
        std::vector<T> args;
        for (size_t i = 0; i < doms.size(); ++i) {
          if (doms[i].empty()) goto next_fluent;
          args.push_back(doms[i][idx[i]]);
        }
        key = ast::compound(f.name, args);
      }
      out.push_back({ast::show(key), semantics::value_of(d, s, key)});
      {
        size_t i = doms.size();
        while (i > 0) {
          --i;
          if (++idx[i] < doms[i].size()) break;
          idx[i] = 0;
          if (i == 0) goto next_fluent;
        }
        if (doms.empty()) goto next_fluent;
      }
    }
  next_fluent:;
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.first < b.first; });
  return out;
}

template <class W>
RunResult<W> run_sim(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b0, State truth_state,
                     T truth_ll, T prog, const RunOptions& opt, const EventSink& sink) {
  projection::ClosedStepper<W> st(e, u, projection::solve_options(solve_limits(opt)));
  RunResult<W> res;
  Config c{ast::compound(ast::names().withpol, {truth_ll, prog}), truth_state, b0, 0};
  std::mt19937_64 g(projection::mix_seed(opt.seed, 0));
  auto wall0 = std::chrono::steady_clock::now();
  Num t0 = truth_state->start;
  Num last_time = t0;
  uint64_t same_time = 0;  // steps since time last moved (a loop without progress)
  auto finish = [&](const char* status, const Config& at) {
    res.status = status;
    res.truth = at.s;
    res.belief = static_cast<belief::Belief<W>>(at.aux);
    res.t = at.s->start;
    Event ev;
    ev.t = at.s->start;
    ev.source = "end";
    ev.status = status;
    ev.message = res.message;
    ev.truth = at.s;
    sink(ev);
  };
  try {
    for (;;) {
      Resolution r = st.resolve(c);
      for (T p : r.printed) {
        Event ev;
        ev.t = c.s->start;  // silent steps take no time (r.at of a jump is already at the wake time)
        ev.source = "print";
        ev.action = p->arg(0);
        sink(ev);
      }
      for (uint32_t note : r.notes)
        if (!(note & projection::kEntryNote)) sink(choice_event(st.solver(), note));
      switch (r.kind) {
        case Resolution::Final:
          finish("final", r.at);
          return res;
        case Resolution::Blocked:
          finish("blocked", r.at);
          return res;
        case Resolution::Jump: {
          Num t = r.time;
          Config next = r.at;
          if (opt.clock == Clock::Tick) {
            Num tick = next_tick(c.s->start, opt.tick);
            if (tick < t) {
              t = tick;
              next.s = semantics::with_start(r.at.s, t);
              next.aux = u.act(static_cast<belief::Belief<W>>(c.aux), ast::compound(ast::names().tupdate, {ast::number(t)}), t);
            }
          }
          if (opt.horizon && *opt.horizon < t) {
            finish("cut", Config{r.at.prog, c.s, c.aux, c.steps});
            return res;
          }
          if (opt.clock == Clock::Realtime) {
            auto due = wall0 + std::chrono::duration<double>((t - t0).to_double());
            std::this_thread::sleep_until(due);
          }
          c = next;
          continue;
        }
        case Resolution::Step: {
          if (opt.max_steps && res.steps >= *opt.max_steps) {
            finish("cut", r.at);
            return res;
          }
          if (r.at.s->start == last_time) {
            if (++same_time > 1000000) {
              std::string what = "the program";
              support::Loc l = projection::describe_loop(r.at.prog, what);
              throw semantics::RuntimeError{
                  l, "no progress: " + what + " takes more than 1000000 steps without time passing (an infinite loop?)"};
            }
          } else {
            last_time = r.at.s->start;
            same_time = 0;
          }
          ++res.steps;
          int pick = r.n - 1;
          if (r.n == 2) pick = uniform(g) < r.ch[0].p.to_double() ? 0 : 1;
          const projection::Child& ch = r.ch[pick];
          c = ch.c;
          if (ch.action && (ch.controller || e.is_reply(ch.action))) {
            Event ev;
            ev.t = r.at.s->start;
            ev.source = ch.controller ? "controller" : "world";
            ev.action = ch.action;
            fill_watch(u, static_cast<belief::Belief<W>>(c.aux), opt, ev);
            sink(ev);
          }
          continue;
        }
      }
    }
  } catch (const RuntimeError& err) {
    res.message = err.message;
    res.loc = err.loc;
    finish("error", c);
  }
  return res;
}

// ------------------------------------------------------------------ external environment

namespace {

struct Child {
  pid_t pid = -1;
  int to = -1, from = -1;
  std::string buf;
  bool eof = false;
  bool reaped = false;
  int status = 0;

  // The command's exit code if it has ended within wait_ms (-1: killed by a
  // signal); nullopt while it still runs.
  std::optional<int> exit_code(int wait_ms) {
    for (int i = 0; pid > 0 && !reaped; ++i) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        reaped = true;
        break;
      }
      if (i * 10 >= wait_ms) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!reaped) return std::nullopt;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  bool start(const std::string& cmd, std::string& err) {
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) {
      err = "cannot create pipes";
      return false;
    }
    pid = fork();
    if (pid < 0) {
      err = "cannot start the environment";
      return false;
    }
    if (pid == 0) {
      setpgid(0, 0);  // its own process group: stopping it stops what sh started
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[0]);
      close(in[1]);
      close(out[0]);
      close(out[1]);
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    setpgid(pid, pid);
    close(in[0]);
    close(out[1]);
    to = in[1];
    from = out[0];
    signal(SIGPIPE, SIG_IGN);
    return true;
  }

  void send(const std::string& line) {
    std::string l = line + "\n";
    const char* p = l.data();
    size_t n = l.size();
    while (n > 0) {
      ssize_t w = write(to, p, n);
      if (w <= 0) return;
      p += w;
      n -= static_cast<size_t>(w);
    }
  }

  // Reads one line; timeout_ms < 0 waits forever. Returns 1 line, 0 timeout, -1 EOF.
  int read_line(std::string& line, int timeout_ms) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms < 0 ? 0 : timeout_ms);
    for (;;) {
      size_t nl = buf.find('\n');
      if (nl != std::string::npos) {
        line = buf.substr(0, nl);
        buf.erase(0, nl + 1);
        return 1;
      }
      if (eof) {
        if (!buf.empty()) {
          line = buf;
          buf.clear();
          return 1;
        }
        return -1;
      }
      int wait = -1;
      if (timeout_ms >= 0) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
        if (left <= 0) return 0;
        wait = static_cast<int>(left);
      }
      pollfd pfd{from, POLLIN, 0};
      int pr = poll(&pfd, 1, wait);
      if (pr == 0) return 0;
      if (pr < 0) continue;
      char tmp[4096];
      ssize_t got = read(from, tmp, sizeof tmp);
      if (got <= 0) {
        eof = true;
        continue;
      }
      buf.append(tmp, static_cast<size_t>(got));
    }
  }

  void stop() {
    if (pid <= 0) return;
    if (to >= 0) close(to);
    to = -1;
    // The command runs in its own process group (pgid = pid): give it half a
    // second to end after its input closes, then SIGTERM the group, then SIGKILL.
    const pid_t group = pid;
    auto alive = [&] {
      if (!reaped) {
        if (waitpid(pid, &status, WNOHANG) == pid) reaped = true;
      }
      return kill(-group, 0) == 0;
    };
    auto wait_gone = [&](int ms) {
      for (int i = 0; i < ms / 25; ++i) {
        if (!alive()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
      }
      return !alive();
    };
    if (!wait_gone(500)) {
      kill(-group, SIGTERM);
      if (!wait_gone(1000)) kill(-group, SIGKILL);
    }
    if (!reaped) waitpid(pid, &status, 0);
    reaped = true;
    pid = -1;
    if (from >= 0) close(from);
    from = -1;
  }
  ~Child() { stop(); }
};

T json_value_term(const nlohmann::json& v) {
  if (v.is_null()) return ast::names().t_nil;
  if (v.is_boolean()) return v.get<bool>() ? ast::names().t_true : ast::names().t_false;
  if (v.is_number_integer()) return ast::number(Num(v.get<int64_t>()));
  if (v.is_number()) {
    auto n = Num::parse(v.dump());
    if (n) return ast::number(*n);
    return ast::number(Num::inexact(v.get<double>()));
  }
  if (v.is_string()) return ast::atom(v.get<std::string>());
  throw std::runtime_error("a value must be a string, number, boolean or null");
}

nlohmann::json term_json(T t) {
  if (t->is_num()) {
    if (auto i = t->num.as_int64()) return *i;
    return t->num.to_double();
  }
  if (t->is_atom()) {
    if (t->op == ast::Op::True) return true;
    if (t->op == ast::Op::False) return false;
    if (t->op == ast::Op::Nil) return nullptr;
    return ast::sym_name(t->name);
  }
  return ast::show(t);
}

}  // namespace

template <class W>
RunResult<W> run_env(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b0, State observed_state,
                     T prog, const RunOptions& opt, const EventSink& sink) {
  RunResult<W> res;
  projection::ClosedStepper<W> st(e, u, projection::solve_options(solve_limits(opt)));  // decides choice points
  Child child;
  std::string err;
  State s = observed_state;
  belief::Belief<W> b = b0;
  T p = prog;
  auto finish = [&](const char* status) {
    res.status = status;
    res.truth = nullptr;
    res.belief = b;
    res.t = s->start;
    Event ev;
    ev.t = s->start;
    ev.source = "end";
    ev.status = status;
    ev.message = res.message;
    sink(ev);
  };
  if (!child.start(opt.env_command, err)) {
    res.message = err;
    finish("error");
    return res;
  }
  std::mt19937_64 g(projection::mix_seed(opt.seed, 0));
  auto wall0 = std::chrono::steady_clock::now();
  Num t0 = s->start;
  size_t lineno = 0;
  try {
    for (;;) {
      belief::View<W> view(u, b);
      e.set_belief(&view);
      semantics::Turn tr = e.turn(p, s);
      std::vector<T> prints;
      if (tr.kind == TurnKind::Silent && tr.printed) e.prints_of(tr.printed, s, prints);  // may read bel
      e.set_belief(nullptr);
      if (tr.kind == TurnKind::Done) {
        finish("final");
        child.stop();
        return res;
      }
      if (tr.kind == TurnKind::Silent) {
        {
          for (T pr : prints) {
            Event ev;
            ev.t = s->start;
            ev.source = "print";
            ev.action = pr->arg(0);
            sink(ev);
          }
        }
        p = tr.prog;
        continue;
      }
      if (tr.kind == TurnKind::Choice) {
        std::vector<uint32_t> notes;
        p = st.decide(b, s, tr, notes);
        sink(choice_event(st.solver(), notes.back()));
        continue;
      }
      if (tr.kind == TurnKind::Step) {
        if (opt.max_steps && res.steps >= *opt.max_steps) {
          finish("cut");
          return res;
        }
        ++res.steps;
        int pick = tr.n - 1;
        if (tr.n == 2) pick = uniform(g) < tr.br[0].p.to_double() ? 0 : 1;
        const semantics::Branch& br = tr.br[pick];
        p = br.prog;
        s = br.s;
        if (br.action) {
          b = u.act(b, br.action, s->start);
          if (br.action->op == ast::Op::Send) {
            nlohmann::ordered_json j;
            j["type"] = "send";
            j["id"] = term_json(br.action->arg(0));
            j["value"] = term_json(br.action->arg(1));
            j["t"] = term_json(ast::number(s->start));
            child.send(j.dump());
          }
          Event ev;
          ev.t = s->start;
          ev.source = "controller";
          ev.action = br.action;
          fill_watch(u, b, opt, ev);
          sink(ev);
        }
        continue;
      }
      // The controller waits: listen to the environment.
      // With --realtime, until the wake time or, if that is later (or never),
      // until the horizon: the wall clock passing T cuts the run at T.
      int timeout = -1;
      bool horizon_first = false;
      if (opt.clock == Clock::Realtime && (tr.wake || opt.horizon)) {
        Num due_t = tr.wake ? *tr.wake : *opt.horizon;
        if (opt.horizon && *opt.horizon < due_t) {
          due_t = *opt.horizon;
          horizon_first = true;
        }
        if (!tr.wake) horizon_first = true;
        auto due = wall0 + std::chrono::duration<double>((due_t - t0).to_double());
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - std::chrono::steady_clock::now()).count();
        timeout = static_cast<int>(std::max<int64_t>(0, left));
      }
      std::string line;
      int got = child.read_line(line, timeout);
      if (got == 0 && horizon_first) {  // realtime: the clock has reached the horizon
        if (s->start < *opt.horizon) s = semantics::with_start(s, *opt.horizon);
        finish("cut");
        return res;
      }
      if (got == 0) {  // realtime: the wake time has come
        Num t = *tr.wake;
        s = semantics::with_start(s, t);
        b = u.act(b, ast::compound(ast::names().tupdate, {ast::number(t)}), t);
        continue;
      }
      if (got < 0) {
        // A command that failed (not found: 127) is an error, not a plan that got stuck.
        auto code = child.exit_code(500);
        if (code && *code != 0) {
          res.message = "the environment command exited with status " + std::to_string(*code) +
                        (*code == 127 ? " (command not found?)" : "") + ": '" + opt.env_command + "'";
          finish("error");
          return res;
        }
        res.message = "the environment closed its output while the program was waiting";
        finish("blocked");
        return res;
      }
      ++lineno;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      nlohmann::json m;
      std::string why;
      try {
        m = nlohmann::json::parse(line);
        if (!m.is_object() || !m.contains("type") || !m["type"].is_string()) why = "expected an object with a \"type\"";
      } catch (const nlohmann::json::exception&) {
        why = "not valid JSON";
      }
      std::string type = why.empty() ? m["type"].get<std::string>() : "";
      if (why.empty() && type == "time") {
        if (!m.contains("t") || !m["t"].is_number()) {
          why = "a time message needs a number \"t\"";
        } else {
          T tv = json_value_term(m["t"]);
          Num t = tv->num;
          if (t < s->start) {
            why = "time goes backwards (" + t.to_string() + " < " + s->start.to_string() + ")";
          } else if (opt.clock != Clock::Realtime) {
            if (opt.horizon && *opt.horizon < t) {
              finish("cut");
              return res;
            }
            s = semantics::with_start(s, t);
            b = u.act(b, ast::compound(ast::names().tupdate, {ast::number(t)}), t);
            continue;
          } else {
            continue;  // --realtime: the wall clock rules
          }
        }
      } else if (why.empty() && type == "reply") {
        if (!m.contains("id") || !m.contains("value")) {
          why = "a reply message needs \"id\" and \"value\"";
        } else {
          T reply;
          try {
            reply = ast::compound("reply", {json_value_term(m["id"]), json_value_term(m["value"])});
          } catch (const std::exception& ex) {
            why = ex.what();
            reply = nullptr;
          }
          if (reply) {
            auto ob = u.observe(b, reply, s->start);
            if (!ob) {
              res.message = ast::show(reply) + " has probability 0 under the model at t=" + s->start.to_string() +
                            " (environment line " + std::to_string(lineno) + ": " + line + ")";
              finish("error");
              return res;
            }
            b = *ob;
            s = e.apply(reply, s);
            Event ev;
            ev.t = s->start;
            ev.source = "world";
            ev.action = reply;
            fill_watch(u, b, opt, ev);
            sink(ev);
            continue;
          }
        }
      } else if (why.empty()) {
        why = "unknown message type \"" + type + "\" (expected \"reply\" or \"time\")";
      }
      res.message = "malformed message from the environment (line " + std::to_string(lineno) + "): " + line + ": " + why;
      finish("error");
      return res;
    }
  } catch (const RuntimeError& ex) {
    e.set_belief(nullptr);
    res.message = ex.message;
    res.loc = ex.loc;
    finish("error");
  }
  return res;
}

template size_t draw_entry<double>(belief::Belief<double>, std::mt19937_64&);
template size_t draw_entry<Rational>(belief::Belief<Rational>, std::mt19937_64&);
template RunResult<double> run_sim<double>(semantics::Engine&, belief::Updater<double>&, belief::Belief<double>, State, T, T,
                                           const RunOptions&, const EventSink&);
template RunResult<Rational> run_sim<Rational>(semantics::Engine&, belief::Updater<Rational>&, belief::Belief<Rational>, State,
                                               T, T, const RunOptions&, const EventSink&);
template RunResult<double> run_env<double>(semantics::Engine&, belief::Updater<double>&, belief::Belief<double>, State, T,
                                           const RunOptions&, const EventSink&);
template RunResult<Rational> run_env<Rational>(semantics::Engine&, belief::Updater<Rational>&, belief::Belief<Rational>, State,
                                               T, const RunOptions&, const EventSink&);

}  // namespace pg::online
