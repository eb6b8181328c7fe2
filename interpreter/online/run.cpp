#include "online/run.hpp"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <type_traits>

#include "ast/printer.hpp"
#include "online/env_message.hpp"
#include "online/env_process.hpp"
#include "online/run_collection.hpp"
#include "projection/closed_loop.hpp"
#include "projection/run_walker.hpp"
#include "projection/sampling.hpp"
#include "support/format.hpp"
#include "support/interrupt.hpp"
#include "support/utf8.hpp"

namespace pg::online {

using projection::Config;
using projection::Resolution;
using semantics::RuntimeError;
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

// Sleeps until `due`, or less when SIGINT/SIGTERM arrives.
void sleep_until_or_interrupt(std::chrono::steady_clock::time_point due) {
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - std::chrono::steady_clock::now()).count();
    if (left <= 0 || support::interrupt_signal()) return;
    pollfd pf{support::interrupt_fd(), POLLIN, 0};
    poll(&pf, 1, static_cast<int>(std::min<int64_t>(left, 1000000)));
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
  for (auto& [k, f] : d.fluents()) {
    if (f.builtin) continue;
    std::vector<domain::DomainElems> doms;
    bool ok = true;
    for (T pd : f.param_domains) {
      auto el = d.domain_elems(pd);
      if (!el) {
        ok = false;
        break;
      }
      doms.push_back(std::move(el));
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
          if (doms[i]->empty()) goto next_fluent;
          args.push_back((*doms[i])[idx[i]]);
        }
        key = ast::compound(f.name, args);
      }
      out.push_back({ast::show(key), semantics::value_of(d, s, key)});
      {
        size_t i = doms.size();
        while (i > 0) {
          --i;
          if (++idx[i] < doms[i]->size()) break;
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
  Config c{projection::closed_program(truth_ll, prog), truth_state, b0, 0};
  std::mt19937_64 g(projection::mix_seed(opt.seed, 0));
  auto wall0 = std::chrono::steady_clock::now();
  Num t0 = truth_state->start;
  projection::RunWalker run(st, std::nullopt, opt.max_steps);
  run.limit_configs(opt.max_configs, "run stopped");
  RunCollection<W> collection(opt.particles || mentions_solve(e.domain(), prog) ? 0 : opt.collect_min, u, e);
  auto finish = [&](const char* status, const Config& at) {
    res.status = status;
    res.truth = at.s;
    res.belief = static_cast<belief::Belief<W>>(at.aux);
    res.t = at.s->start;
    res.steps = run.steps();
    Event ev;
    ev.t = at.s->start;
    ev.source = "end";
    ev.status = status;
    ev.message = res.message;
    ev.truth = at.s;
    sink(ev);
  };
  // A mistake in the program ends the run with status error, at `at`.
  auto failed = [&](const RuntimeError& err, const Config& at) {
    res.message = err.message;
    res.loc = err.loc;
    finish("error", at);
    return res;
  };
  try {
    for (;;) {
      if (int sig = support::interrupt_signal()) {
        res.message = "interrupted by " + support::signal_text(sig);
        finish("interrupted", c);
        return res;
      }
      projection::RunWalker::Move m = run.next(c, [&] { return uniform(g); });
      const Resolution& r = m.res;
      for (T p : r.printed) {
        Event ev;
        ev.t = c.s->start;  // silent steps take no time (r.at of a jump is already at the wake time)
        ev.source = "print";
        ev.action = p->arg(0);
        sink(ev);
      }
      for (uint32_t note : r.notes)
        if (!(note & projection::kEntryNote)) sink(choice_event(st.solver(), note));
      switch (m.kind) {
        case projection::RunWalker::Kind::Error:
          return failed(*r.error, c);
        case projection::RunWalker::Kind::Final:
          finish("final", r.at);
          return res;
        case projection::RunWalker::Kind::Blocked:
          finish("blocked", r.at);
          return res;
        case projection::RunWalker::Kind::CutSteps:
          finish("cut", r.at);
          return res;
        case projection::RunWalker::Kind::CutHorizon:  // not given a horizon: the jump decides (after the tick)
        case projection::RunWalker::Kind::Jump: {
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
            sleep_until_or_interrupt(std::chrono::time_point_cast<std::chrono::steady_clock::duration>(due));
            if (support::interrupt_signal()) continue;  // ends at the time reached, not at t
          }
          c = next;
          collection.at_new_time(c);
          continue;
        }
        case projection::RunWalker::Kind::Step: {
          const projection::Child& ch = r.ch[m.pick];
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
  } catch (const RuntimeError& err) {  // the engine's (a --watch belief, the truth's draws): a value from here up
    return failed(err, c);
  }
  return res;
}

// ------------------------------------------------------------------ external environment

namespace {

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

int timeout_ms(const std::optional<double>& seconds) {
  if (!seconds) return -1;
  return static_cast<int>(std::min(*seconds * 1000.0, 2e9));
}

std::string seconds_text(double s) {
  std::string t = support::fmt_num(s);
  return t + (t == "1" ? " second" : " seconds");
}

}  // namespace

template <class W>
RunResult<W> run_env(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b0, State observed_state,
                     T prog, const RunOptions& opt, const EventSink& sink) {
  RunResult<W> res;
  projection::ClosedStepper<W> st(e, u, projection::solve_options(solve_limits(opt)));  // decides choice points
  EnvProcess child;
  std::string err;
  State s = observed_state;
  belief::Belief<W> b = b0;
  T p = projection::closed_program(ast::names().t_nil, prog);
  projection::RunWalker run(st, std::nullopt, opt.max_steps);
  run.limit_configs(opt.max_configs, "run stopped");
  auto finish = [&](const char* status) {
    res.status = status;
    res.steps = run.steps();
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
  // A mistake in the program ends the run with status error.
  auto end_with_error = [&](const RuntimeError& mistake) {
    e.set_belief(nullptr);
    res.message = mistake.message;
    res.loc = mistake.loc;
    finish("error");
    return res;
  };
  // A signal ends the run: its end event, then the environment is stopped at once.
  auto interrupted = [&] {
    res.message = "interrupted by " + support::signal_text(support::interrupt_signal());
    finish("interrupted");
    child.stop(true);
    return res;
  };
  auto fail = [&](std::string msg) {
    res.message = std::move(msg);
    finish("error");
    return res;
  };
  if (!child.start(opt.env_command, err)) return fail(err);
  std::mt19937_64 g(projection::mix_seed(opt.seed, 0));
  auto wall0 = std::chrono::steady_clock::now();
  Num t0 = s->start;
  size_t lineno = 0;
  const int env_timeout = timeout_ms(opt.env_timeout);
  const std::string silent = opt.env_timeout ? "the environment sent nothing for " + seconds_text(*opt.env_timeout) +
                                                   " while the program was waiting (--env-timeout)"
                                             : "";
  try {
    for (;;) {
      if (support::interrupt_signal()) return interrupted();
      // The controller's moves, through the same stepper as the simulated
      // world (with no world model: the environment is the world).
      projection::RunWalker::Move m = run.next(Config{p, s, b, 0}, [&] { return uniform(g); });
      const Resolution& r = m.res;
      for (T pr : r.printed) {
        Event ev;
        ev.t = s->start;
        ev.source = "print";
        ev.action = pr->arg(0);
        sink(ev);
      }
      for (uint32_t note : r.notes)
        if (!(note & projection::kEntryNote)) sink(choice_event(st.solver(), note));
      p = r.at.prog;
      std::optional<Num> wake;
      switch (m.kind) {
        case projection::RunWalker::Kind::Error:
          return end_with_error(*r.error);
        case projection::RunWalker::Kind::Final:
          finish("final");
          child.stop(false);
          return res;
        case projection::RunWalker::Kind::CutSteps:
          finish("cut");
          return res;
        case projection::RunWalker::Kind::Step: {
          const projection::Child& br = r.ch[m.pick];
          p = br.c.prog;
          s = br.c.s;
          b = static_cast<belief::Belief<W>>(br.c.aux);  // the stepper put the action into the belief
          if (!br.action) continue;
          if (br.action->op == ast::Op::Send) {
            nlohmann::ordered_json j;
            j["type"] = "send";
            j["id"] = term_json(br.action->arg(0));
            j["value"] = term_json(br.action->arg(1));
            j["t"] = term_json(ast::number(s->start));
            // Blocks while the environment does not read; never drops the message.
            switch (child.send(j.dump(), env_timeout)) {
              case EnvProcess::Io::Ok:
                break;
              case EnvProcess::Io::Interrupted:
                return interrupted();
              case EnvProcess::Io::Timeout:
                return fail("the environment read nothing for " + seconds_text(*opt.env_timeout) +
                            " while pgolog was sending " + ast::show(br.action) + " (--env-timeout)");
              case EnvProcess::Io::Eof:
              case EnvProcess::Io::TooLong:
              case EnvProcess::Io::Closed: {
                bool failed = false;
                int code = 0;
                auto how = child.ended(500, failed, code);
                return fail("the environment no longer reads its input, so " + ast::show(br.action) +
                            " could not be delivered" + (how ? " (the command " + *how + ")" : ""));
              }
            }
          }
          Event ev;
          ev.t = s->start;
          ev.source = "controller";
          ev.action = br.action;
          fill_watch(u, b, opt, ev);
          sink(ev);
          continue;
        }
        case projection::RunWalker::Kind::Jump:
        case projection::RunWalker::Kind::CutHorizon:  // not given a horizon
          wake = r.time;
          break;
        case projection::RunWalker::Kind::Blocked:
          break;
      }
      // The controller waits: listen to the environment.
      // With --realtime, until the wake time or, if that is later (or never),
      // until the horizon: the wall clock passing T cuts the run at T.
      int timeout = -1;
      bool horizon_first = false;
      if (opt.clock == Clock::Realtime && (wake || opt.horizon)) {
        Num due_t = wake ? *wake : *opt.horizon;
        if (opt.horizon && *opt.horizon < due_t) {
          due_t = *opt.horizon;
          horizon_first = true;
        }
        if (!wake) horizon_first = true;
        auto due = wall0 + std::chrono::duration<double>((due_t - t0).to_double());
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - std::chrono::steady_clock::now()).count();
        timeout = static_cast<int>(std::clamp<int64_t>(left, 0, 2000000000));
      }
      bool silence_first = env_timeout >= 0 && (timeout < 0 || env_timeout < timeout);
      std::string line;
      EnvProcess::Io got = child.read_line(line, silence_first ? env_timeout : timeout);
      if (got == EnvProcess::Io::Interrupted) return interrupted();
      if (got == EnvProcess::Io::Timeout && silence_first) return fail(silent);
      if (got == EnvProcess::Io::Timeout && horizon_first) {  // realtime: the clock has reached the horizon
        if (s->start < *opt.horizon) s = semantics::with_start(s, *opt.horizon);
        finish("cut");
        return res;
      }
      if (got == EnvProcess::Io::Timeout) {  // realtime: the wake time has come
        s = r.at.s;  // the stepper's jump: the clock at the wake time, the belief with its tUpdate
        b = static_cast<belief::Belief<W>>(r.at.aux);
        continue;
      }
      if (got == EnvProcess::Io::Eof || got == EnvProcess::Io::Closed) {
        // A command that failed (not found: 127, or killed) is an error, not a plan that got stuck.
        bool failed = false;
        int code = 0;
        auto how = child.ended(500, failed, code);
        if (how && failed)
          return fail("the environment command " + *how + (code == 127 ? " (command not found?)" : "") + ": '" +
                      support::quote_prefix(opt.env_command) + "'");
        res.message = "the environment closed its output while the program was waiting";
        finish("blocked");
        return res;
      }
      ++lineno;
      if (got == EnvProcess::Io::TooLong)
        return fail("line " + std::to_string(lineno) + " from the environment is longer than " +
                    std::to_string(kMaxEnvLine) + " bytes (the maximum): " + support::quote_prefix(line) );
      EnvMessage msg = parse_env_message(line);
      std::string why = msg.why;
      switch (msg.kind) {
        case EnvMessage::Kind::Blank:
          continue;
        case EnvMessage::Kind::Time:
          if (msg.t < s->start) {
            why = "time goes backwards (" + msg.t.to_string() + " < " + s->start.to_string() + ")";
            break;
          }
          if (opt.clock == Clock::Realtime) continue;  // --realtime: the wall clock rules
          if (opt.horizon && *opt.horizon < msg.t) {
            finish("cut");
            return res;
          }
          s = semantics::with_start(s, msg.t);
          b = u.act(b, ast::compound(ast::names().tupdate, {ast::number(msg.t)}), msg.t);
          run.time_moved();
          continue;
        case EnvMessage::Kind::Reply: {
          auto ob = u.observe(b, msg.reply, s->start);
          if (!ob)
            return fail(ast::show(msg.reply) + " has probability 0 under the model at t=" + s->start.to_string() +
                        " (environment line " + std::to_string(lineno) + ": " + support::quote_prefix(line) + ")");
          b = *ob;
          s = e.apply(msg.reply, s);
          Event ev;
          ev.t = s->start;
          ev.source = "world";
          ev.action = msg.reply;
          fill_watch(u, b, opt, ev);
          sink(ev);
          continue;
        }
        case EnvMessage::Kind::Bad:
          break;
      }
      return fail("malformed message from the environment (line " + std::to_string(lineno) +
                  "): " + support::quote_prefix(line) + ": " + why);
    }
  } catch (const RuntimeError& ex) {  // the engine's: a value from here up
    return end_with_error(ex);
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
