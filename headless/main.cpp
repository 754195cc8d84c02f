// ersa: the command line of the ERSA study simulator.
#include <algorithm>
#include <iostream>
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
  app.set_version_flag("--version", std::string("ersa ") + ERSA_VERSION);
  app.require_subcommand(1);
  auto registry = command_registry();
  std::stable_sort(registry.begin(), registry.end(), [](auto& a, auto& b) { return a.order < b.order; });
  std::vector<Command> commands(registry.size());
  for (std::size_t i = 0; i < registry.size(); ++i) registry[i].add(app, commands[i]);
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
