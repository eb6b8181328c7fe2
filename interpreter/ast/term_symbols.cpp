// Symbols: the table of interned names (sym, sym_name).
#include "ast/term.hpp"

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace pg::ast {
namespace {

// Names are appended under a lock and read without one: they live in
// fixed chunks that never move.
constexpr size_t kChunk = 4096, kMaxChunks = 4096;
struct SymTable {
  std::mutex m;
  std::unordered_map<std::string, Sym> ids;
  std::atomic<std::string*> chunks[kMaxChunks] = {};
  size_t count = 0;
};
SymTable& symtab() {
  static SymTable* t = new SymTable;
  return *t;
}

}  // namespace

Sym sym(std::string_view name) {
  SymTable& t = symtab();
  std::lock_guard<std::mutex> g(t.m);
  auto it = t.ids.find(std::string(name));
  if (it != t.ids.end()) return it->second;
  size_t id = t.count;
  if (id / kChunk >= kMaxChunks) throw std::length_error("too many distinct names");
  if (id % kChunk == 0) t.chunks[id / kChunk].store(new std::string[kChunk], std::memory_order_release);
  t.chunks[id / kChunk].load(std::memory_order_relaxed)[id % kChunk] = std::string(name);
  ++t.count;
  t.ids.emplace(std::string(name), static_cast<Sym>(id));
  return static_cast<Sym>(id);
}

const std::string& sym_name(Sym s) {
  return symtab().chunks[s / kChunk].load(std::memory_order_acquire)[s % kChunk];
}

}  // namespace pg::ast
