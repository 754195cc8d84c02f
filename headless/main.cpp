// ersa: the command line of the ERSA study simulator.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.hpp"

int main(int argc, char** argv) {
  using namespace ersa::cli;
  CLI::App app{
      "ersa - simulate programming a KUKA LWR IV with Extended Robot State Automata (ERSA)\n"
      "by kinesthetic guiding and haptic gestures, run the taught programs in a Bullet cell and score them.\n"
      "Exit codes: 0 success, 1 input judged and found wanting (e.g. an invalid program), 2 bad usage or\n"
      "unreadable input.",
      "ersa"};
  app.set_version_flag("--version", version_text());
  app.require_subcommand(1);
  auto registry = command_registry();
  std::stable_sort(registry.begin(), registry.end(), [](auto& a, auto& b) { return a.order < b.order; });
  std::vector<Command> commands(registry.size());
  for (std::size_t i = 0; i < registry.size(); ++i) registry[i].add(app, commands[i]);
  // A first word that is no command: say so by name (CLI11 alone reports "arguments were not expected").
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      found = found || sub->get_name() == argv[1];
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::cerr << "ersa: unknown command '" << argv[1] << "' (commands: " << known << "; ersa --help)\n";
      return kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  for (auto& c : commands)
    if (c.app && c.app->parsed()) {
      try {
        return c.run();
      } catch (const std::exception& e) {
        std::cerr << "ersa " << c.app->get_name() << ": " << e.what() << "\n";
        return kExitUsage;
      }
    }
  return kExitUsage;
}
