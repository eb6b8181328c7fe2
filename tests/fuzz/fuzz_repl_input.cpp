// libFuzzer target: the REPL's input reader (cmd_repl.cpp): lines are
// gathered into inputs with InputScanner, which must agree with
// input_complete on the whole text; each complete input, or one holding
// ill-formed UTF-8, is parsed as the session does (parse_file), and its
// diagnostics rendered.
#include <string>

#include "fuzz_common.hpp"
#include "support/utf8.hpp"

namespace {

void require(bool c) {
  if (!c) __builtin_trap();
}

void parse_input(const std::string& text) {
  uint32_t id = pg::support::sources().add("<input>", "", text);
  pg::support::Diagnostics diags;
  (void)pg::syntax::parse_file(id, diags);
  diags.sort();
  std::string shown = pg::support::render_all(diags, false);
  require(pg::support::invalid_utf8_at(shown) == std::string::npos);  // stderr text stays UTF-8
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  pg::fuzz::on_big_stack([&] {
    pg::syntax::InputScanner scanner;
    std::string buf;
    size_t i = 0;
    while (i < text.size()) {
      size_t nl = text.find('\n', i);
      std::string line = text.substr(i, nl == std::string::npos ? std::string::npos : nl - i);
      i = nl == std::string::npos ? text.size() : nl + 1;
      buf += line;
      buf += '\n';
      if (pg::support::invalid_utf8_at(line) != std::string::npos) {
        parse_input(buf);
        buf.clear();
        scanner.clear();
        continue;
      }
      scanner.add(line);
      scanner.add("\n");
      require(scanner.complete() == pg::syntax::input_complete(buf));
      if (!scanner.complete()) continue;
      parse_input(buf);
      buf.clear();
      scanner.clear();
    }
    if (!buf.empty()) parse_input(buf);
  });
  return 0;
}
