// Source files and locations: the text of every loaded file, addressed by id.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pg::support {

// A position in a loaded source: file id, 1-based line and column, and the
// byte length of the offending text (at least 1 when known).
struct Loc {
  uint32_t file = 0;  // 0 = no location
  uint32_t line = 0;
  uint32_t col = 0;
  uint32_t len = 1;
  bool known() const { return file != 0; }
};

// One loaded file (or a string given on the command line, or stdlib text).
struct SourceFile {
  uint32_t id = 0;
  std::string name;  // as shown in diagnostics
  std::string path;  // for include resolution ("" when not a real file)
  std::string text;
  std::vector<uint32_t> line_starts;  // byte offsets of each line start
  // Line and column (1-based, column counts bytes) of a byte offset.
  Loc loc_of(size_t offset, size_t len = 1) const;
  // The text of line `line` (1-based) without its newline.
  std::string_view line_text(uint32_t line) const;
};

// Owns every source; ids start at 1. Not thread-safe for adding.
class SourceManager {
 public:
  // Adds a source with the given display name and text; returns its id.
  uint32_t add(std::string name, std::string path, std::string text);
  const SourceFile& get(uint32_t id) const { return *files_.at(id - 1); }
  size_t size() const { return files_.size(); }

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;
};

// The process-wide source manager (diagnostics need it to show lines).
SourceManager& sources();

}  // namespace pg::support
