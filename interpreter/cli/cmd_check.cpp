#include "cli/common.hpp"

namespace pg::cli {

int cmd_check(const std::vector<std::string>& args) {
  po::options_description opts("Options");
  opts.add_options()("help,h", "show this help")
      ("main", po::value<std::string>()->default_value("main"), "entry procedure checked for GOLOG_rp legality")
      ("file", po::value<std::vector<std::string>>(), "input files");
  po::positional_options_description pos;
  pos.add("file", -1);
  po::variables_map vm;
  int rc = parse_options("check", "FILE... [--main NAME]\n\nParse and statically check a domain; prints nothing and exits 0 when clean.", opts, pos, args, vm);
  if (rc >= 0) return rc;
  if (!vm.count("file")) return usage_error("check", "no input file");
  // Each file is a domain of its own (a domain split over files uses include/1).
  bool failed = false;
  for (auto& f : vm["file"].as<std::vector<std::string>>()) {
    domain::Domain d;
    support::Diagnostics diags;
    load_domain({f}, d, diags);
    if (!diags.has_errors()) {
      check::CheckOptions co;
      co.main = vm["main"].as<std::string>();
      check::check_domain(d, diags, co);
    }
    print_diags(diags);
    failed = failed || diags.has_errors();
  }
  return failed ? kFail : kOk;
}

}  // namespace pg::cli
