// ersa calibrate CALIBRATION.yaml --out DIR [--jobs N] [--population FILE]
#include <filesystem>
#include <iostream>

#include "batch/calibration.hpp"
#include "cli_common.hpp"

namespace ersa::cli {


void add_calibrate(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "calibrate",
      "Fit a simulated participant population to a real study's results: runs real simulated studies of\n"
      "the base study at design points of the free parameters (the same people at every point), fits a\n"
      "response surface to the targets (mean PAC-U-style level, hint share, error ranking, finishing),\n"
      "evaluates the fitted point once more and writes the fitted population as a study file, plus\n"
      "DIR/fit_report.md and DIR/fit.json, all under DIR. Rerunning the same command continues. Format:\n"
      "docs/formats/calibration.md; method and the shipped fit: docs/study.md.");
  auto opt = std::make_shared<batch::CalibrationOptions>();
  app->add_option("calibration", opt->file, "calibration file (YAML), e.g. scenarios/calibration/paper.yaml")->required();
  app->add_option("-o,--out", opt->out_dir, "work directory: the points' studies, fit.json, fit_report.md (reused to continue)")->required();
  app->add_option("-j,--jobs", opt->jobs, "participants run at the same time")->check(CLI::Range(1, 4096));
  app->add_option("--population", opt->population,
                  "write the fitted population here (default: DIR/ under output.population's file name; naming the shipped file "
                  "replaces it, deliberately: rerunning the same command runs nothing again)");
  cmd.app = app;
  cmd.run = [=]() {
    batch::CalibrationOptions o = *opt;
    o.exe = participant_exe();
    o.version = version_text();
    return batch::run_calibration(o);
  };
}

ERSA_REGISTER_COMMAND(75, add_calibrate);

}  // namespace ersa::cli
