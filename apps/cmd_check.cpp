// rlrepro check: run the analytical checks (closed-form or brute-force answers). Exits non-zero
// when any selected check fails.
#include <iostream>

#include "checks/check.hpp"
#include "command_registry.hpp"
#include "core/error.hpp"

namespace {
rlrepro::cli::CommandRegistrar reg("", 30, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Run the analytical checks (rlrepro check --list | NAME... | --all)");
  struct Opts {
    bool list = false, all = false, json = false;
    std::vector<std::string> names;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_flag("--list", o->list, "Name every check with its claim");
  cmd->add_flag("--all", o->all, "Run every check");
  cmd->add_flag("--json", o->json, "Print one JSON array of results");
  cmd->add_option("names", o->names, "Checks to run");
  cmd->callback([o] {
    namespace ck = rlrepro::checks;
    if (o->list) {
      for (const auto& c : ck::all_checks()) std::cout << c.name << "\t" << c.claim << "\n";
      return;
    }
    if (o->all == !o->names.empty()) rlrepro::fail("check: give either --all or one or more check names (see --list)");
    std::vector<const ck::CheckInfo*> selected;
    if (o->all)
      for (const auto& c : ck::all_checks()) selected.push_back(&c);
    for (const auto& n : o->names) selected.push_back(&ck::find_check(n));
    nlohmann::json out = nlohmann::json::array();
    int failed = 0;
    for (const auto* c : selected) {
      const ck::CheckResult res = c->run();
      failed += !res.pass();
      if (o->json) {
        out.push_back(ck::to_json(res));
      } else {
        std::cout << ck::to_text(res) << std::flush;
      }
    }
    if (o->json) std::cout << out.dump(2) << "\n";
    if (!o->json) std::cout << (selected.size() - failed) << " of " << selected.size() << " checks passed\n";
    if (failed) throw CLI::RuntimeError(1);
  });
});
}  // namespace
