#include "support/source.hpp"

#include <algorithm>

namespace pg::support {

Loc SourceFile::loc_of(size_t offset, size_t len) const {
  auto it = std::upper_bound(line_starts.begin(), line_starts.end(), offset);
  uint32_t line = static_cast<uint32_t>(it - line_starts.begin());
  if (line == 0) line = 1;
  uint32_t col = static_cast<uint32_t>(offset - line_starts[line - 1]) + 1;
  return Loc{id, line, col, static_cast<uint32_t>(len == 0 ? 1 : len)};
}

std::string_view SourceFile::line_text(uint32_t line) const {
  if (line == 0 || line > line_starts.size()) return {};
  size_t b = line_starts[line - 1];
  size_t e = line < line_starts.size() ? line_starts[line] : text.size();
  std::string_view v(text.data() + b, e - b);
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.remove_suffix(1);
  return v;
}

uint32_t SourceManager::add(std::string name, std::string path, std::string text) {
  auto f = std::make_unique<SourceFile>();
  f->id = static_cast<uint32_t>(files_.size() + 1);
  f->name = std::move(name);
  f->path = std::move(path);
  f->text = std::move(text);
  f->line_starts.push_back(0);
  for (size_t i = 0; i < f->text.size(); ++i)
    if (f->text[i] == '\n') f->line_starts.push_back(static_cast<uint32_t>(i + 1));
  files_.push_back(std::move(f));
  return files_.back()->id;
}

SourceManager& sources() {
  static SourceManager m;
  return m;
}

}  // namespace pg::support
