// Diagnostics: user mistakes as data, collected, sorted and rendered in GNU
// format with the source line and a caret.
#pragma once
#include <string>
#include <vector>

#include "support/source.hpp"

namespace pg::support {

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity = Severity::Error;
  Loc loc;
  std::string message;  // lowercase, names quoted: "undefined procedure 'foo/1'"
};

class Diagnostics {
 public:
  void error(Loc loc, std::string msg) { add(Severity::Error, loc, std::move(msg)); }
  void warning(Loc loc, std::string msg) { add(Severity::Warning, loc, std::move(msg)); }
  void note(Loc loc, std::string msg) { add(Severity::Note, loc, std::move(msg)); }
  void add(Severity s, Loc loc, std::string msg);
  bool has_errors() const { return errors_ > 0; }
  size_t error_count() const { return errors_; }
  const std::vector<Diagnostic>& all() const { return items_; }
  // Sorts by (file, line, col) keeping insertion order for ties; removes exact duplicates.
  void sort();
  void clear() { items_.clear(); errors_ = 0; }
  void append(const Diagnostics& other);

 private:
  std::vector<Diagnostic> items_;
  size_t errors_ = 0;
};

// Renders one diagnostic: "file:line:col: error: msg\n  source line\n  ^~~~\n".
std::string render(const Diagnostic& d, bool colour);
// Renders all diagnostics in order.
std::string render_all(const Diagnostics& ds, bool colour);

}  // namespace pg::support
