// libFuzzer target: parse, load and check a .pg file (pgolog check).
#include "check/checker.hpp"
#include "fuzz_common.hpp"
#include "support/diagnostics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  pg::fuzz::on_big_stack([&] {
    pg::domain::Domain d;
    pg::support::Diagnostics diags;
    pg::fuzz::load_input(d, text, diags);
    pg::check::CheckOptions co;
    pg::check::check_domain(d, diags, co);
    diags.sort();
    (void)pg::support::render_all(diags, false);  // rendering must cope with any text
  });
  return 0;
}
