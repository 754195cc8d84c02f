// ersa validate PROGRAM.json [--json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "ersa/program_json.hpp"
#include "ersa/validator.hpp"

namespace ersa::cli {

void add_validate(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand("validate",
                                  "Check an ERSA program: determinism, references, variable indices, object-relative\n"
                                  "moves without an object, restore before save (on every path), unreachable and final\n"
                                  "states. Exit 0 valid, 1 invalid, 2 unreadable or malformed.");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  app->add_option("program", *path, "program JSON file (format ersa-program v1)")->required();
  app->add_flag("--json", *as_json, "print the diagnostics as JSON on stdout");
  cmd.app = app;
  cmd.run = [path, as_json]() {
    auto program = load_program_file(*path);
    if (!program) {
      std::cerr << "ersa validate: " << program.error().message << "\n";
      return kExitUsage;
    }
    const auto diagnostics = validate(*program);
    const bool ok = !has_errors(diagnostics);
    if (*as_json) {
      nlohmann::ordered_json j;
      j["program"] = *path;
      j["valid"] = ok;
      j["diagnostics"] = nlohmann::ordered_json::array();
      for (const auto& d : diagnostics) {
        nlohmann::ordered_json dj;
        dj["code"] = d.code;
        dj["severity"] = std::string(to_string(d.severity));
        dj["message"] = d.message;
        if (d.state) dj["state"] = program->states()[*d.state].name;
        if (d.transition) dj["transition"] = *d.transition;
        j["diagnostics"].push_back(dj);
      }
      std::cout << j.dump(2) << "\n";
    } else {
      const auto& p = *program;
      int n_err = 0, n_warn = 0;
      for (const auto& d : diagnostics) {
        std::cout << *path << ": " << to_string(d.severity) << " [" << d.code << "] " << d.message << "\n";
        n_err += d.severity == Severity::Error;
        n_warn += d.severity == Severity::Warning;
      }
      std::cout << *path << ": program \"" << p.name() << "\": " << p.states().size() << " states, "
                << p.transitions().size() << " transitions, " << p.inputs().size() << " inputs, " << p.variables()
                << " pose variable(s); " << (ok ? "valid" : "INVALID") << " (" << n_err << " error(s), " << n_warn
                << " warning(s))\n";
    }
    return ok ? kExitOk : kExitInvalid;
  };
}

ERSA_REGISTER_COMMAND(10, add_validate);

}  // namespace ersa::cli
