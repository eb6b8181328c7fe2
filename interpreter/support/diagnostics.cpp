#include "support/diagnostics.hpp"

#include <algorithm>
#include <tuple>

#include "support/utf8.hpp"

namespace pg::support {

void Diagnostics::add(Severity s, Loc loc, std::string msg) {
  if (s == Severity::Error) ++errors_;
  items_.push_back(Diagnostic{s, loc, std::move(msg)});
}

void Diagnostics::append(const Diagnostics& other) {
  for (auto& d : other.items_) add(d.severity, d.loc, d.message);
}

void Diagnostics::sort() {
  // A note belongs to the diagnostic before it and stays right after it.
  struct Item {
    Diagnostic d;
    Loc key;
    size_t group, order;
  };
  std::vector<Item> items;
  size_t group = 0;
  Loc key;
  for (size_t i = 0; i < items_.size(); ++i) {
    if (items_[i].severity != Severity::Note || i == 0) {
      group = i;
      key = items_[i].loc;
    }
    items.push_back(Item{items_[i], key, group, i});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return std::tie(a.key.file, a.key.line, a.key.col, a.group, a.order) <
           std::tie(b.key.file, b.key.line, b.key.col, b.group, b.order);
  });
  std::vector<Diagnostic> out;
  auto same = [](const Diagnostic& a, const Diagnostic& b) {
    return a.severity == b.severity && a.loc.file == b.loc.file && a.loc.line == b.loc.line &&
           a.loc.col == b.loc.col && a.message == b.message;
  };
  for (size_t i = 0; i < items.size(); ++i) {
    // Drop an exact repetition of a whole group (same first diagnostic).
    bool dup = false;
    if (items[i].d.severity != Severity::Note)
      for (auto& o : out)
        if (same(o, items[i].d)) dup = true;
    if (dup) {
      size_t g = items[i].group;
      while (i + 1 < items.size() && items[i + 1].group == g) ++i;
      continue;
    }
    out.push_back(items[i].d);
  }
  items_ = std::move(out);
  errors_ = static_cast<size_t>(
      std::count_if(items_.begin(), items_.end(), [](auto& d) { return d.severity == Severity::Error; }));
}

namespace {

// `s` with every byte outside well-formed, printable UTF-8 replaced by '?'
// (tabs kept), and a window's cut-off partial characters at either end too.
std::string printable_bytes(std::string_view s) {
  std::string out(s);
  size_t i = 0;
  while (i < out.size()) {
    size_t bad = invalid_utf8_at(std::string_view(out).substr(i));
    size_t stop = bad == std::string_view::npos ? out.size() : i + bad;
    for (; i < stop; ++i) {
      unsigned char c = static_cast<unsigned char>(out[i]);
      if ((c < 0x20 && c != '\t') || c == 0x7F) out[i] = '?';
    }
    if (i < out.size()) out[i++] = '?';
  }
  return out;
}

// A message as shown: each 'quoted' piece longer than 80 bytes cut to a
// prefix, and the whole at most 1000 bytes (a huge input is never repeated).
std::string shown_message(const std::string& msg) {
  std::string out;
  size_t i = 0;
  while (i < msg.size()) {
    size_t q = msg.find('\'', i);
    size_t close = q == std::string::npos ? std::string::npos : msg.find('\'', q + 1);
    if (close == std::string::npos) {
      out.append(msg, i, std::string::npos);
      break;
    }
    out.append(msg, i, q + 1 - i);
    out += quote_prefix(std::string_view(msg).substr(q + 1, close - q - 1), 80);
    out += '\'';
    i = close + 1;
  }
  return quote_prefix(out, 1000);
}

}  // namespace

std::string render(const Diagnostic& d, bool colour) {
  const char* label = d.severity == Severity::Error ? "error" : d.severity == Severity::Warning ? "warning" : "note";
  const char* c_on = !colour ? "" : d.severity == Severity::Error ? "\033[1;31m" : d.severity == Severity::Warning ? "\033[1;35m" : "\033[1;36m";
  const char* bold = colour ? "\033[1m" : "";
  const char* off = colour ? "\033[0m" : "";
  std::string out;
  if (d.loc.known() && d.loc.file <= sources().size()) {
    const SourceFile& f = sources().get(d.loc.file);
    out += bold + f.name + ":" + std::to_string(d.loc.line) + ":" + std::to_string(d.loc.col) + ":" + off + " ";
    out += std::string(c_on) + label + ":" + off + " " + shown_message(d.message) + "\n";
    // A long line is shown as a window of at most kShownLine bytes around
    // the column, its cut ends marked "..."; bytes that are not printable
    // UTF-8 text are shown as '?', one for one, so that the caret stays aligned.
    std::string_view full = f.line_text(d.loc.line);
    constexpr size_t kShownLine = 160;
    size_t from = 0;
    if (full.size() > kShownLine && d.loc.col > kShownLine / 2) from = std::min<size_t>(d.loc.col - kShownLine / 2, full.size() - kShownLine);
    std::string line = printable_bytes(full.substr(from, kShownLine));
    uint32_t col = d.loc.col - static_cast<uint32_t>(from);
    out += from > 0 ? "  ..." : "  ";
    out += line;
    if (from + kShownLine < full.size()) out += "...";
    out += from > 0 ? "\n     " : "\n  ";
    for (uint32_t i = 1; i < col && i - 1 < line.size(); ++i) out += line[i - 1] == '\t' ? '\t' : ' ';
    out += c_on;
    out += '^';
    uint32_t avail = line.size() >= col ? static_cast<uint32_t>(line.size() - col + 1) : 1;
    uint32_t len = std::min(d.loc.len, avail);
    for (uint32_t i = 1; i < len; ++i) out += '~';
    out += off;
    out += "\n";
  } else {
    out += std::string("pgolog: ") + c_on + label + ":" + off + " " + shown_message(d.message) + "\n";
  }
  return out;
}

std::string render_all(const Diagnostics& ds, bool colour) {
  std::string out;
  for (auto& d : ds.all()) out += render(d, colour);
  return out;
}

}  // namespace pg::support
