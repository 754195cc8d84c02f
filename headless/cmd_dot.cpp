// ersa dot PROGRAM.json [-o FILE]
#include <iostream>

#include "cli_common.hpp"
#include "ersa/dot.hpp"
#include "ersa/program_json.hpp"

namespace ersa::cli {

void add_dot(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand("dot",
                                  "Draw a program as a Graphviz DOT graph in the manner of the paper's Fig. 2 (edges\n"
                                  "labelled input: update, one colour per update kind). Render with: dot -Tsvg FILE.dot");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  app->add_option("program", *path, "program JSON file")->required();
  app->add_option("-o,--output", *out, "write the DOT text here instead of stdout");
  cmd.app = app;
  cmd.run = [path, out]() {
    auto program = load_program_file(*path);
    if (!program) {
      std::cerr << "ersa dot: " << program.error().message << "\n";
      return kExitUsage;
    }
    const std::string dot = program_to_dot(*program);
    if (out->empty()) {
      std::cout << dot;
      return kExitOk;
    }
    return write_file_atomic(*out, dot) ? kExitOk : kExitUsage;
  };
}

ERSA_REGISTER_COMMAND(20, add_dot);

}  // namespace ersa::cli
