// `octoarm <command> ...`: one binary, git-style subcommands (SPEC.md).

#include <glog/logging.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "app/cli.h"
#include "app/commands.h"
#include "core/version.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

// The command table: name, one line for --help, entry point.
constexpr Command kCommands[] = {
    {"simulate", "simulate the arm under the sensory feedback law (simulation.json)", octoarm::app::SimulateMain},
    {"equilibrium", "solve the static closed loop directly (equilibrium.json)", octoarm::app::EquilibriumMain},
    {"pursuit", "the closest point's path against classical pursuit and motion camouflage (pursuit.json)",
     octoarm::app::PursuitMain},
    {"stability",
     "the closed loop linearised about its equilibrium: eigenvalues, modes, flutter boundary "
     "(stability.json)",
     octoarm::app::StabilityMain},
    {"reproduce", "every simulated figure of the paper, the sweeps and the stability map on one page",
     octoarm::app::ReproduceMain},
    {"synth", "simulate a scenario and render it into a session folder with truth.json", octoarm::app::SynthMain},
    {"track", "track the arm's centerline in every frame of a session (tracking.json, overlay.mp4)",
     octoarm::app::TrackMain},
    {"reconstruct", "smooth arm, curvature, bend point and speed of a session (reconstruction.json)",
     octoarm::app::ReconstructMain},
    {"compare", "video against simulation: bend-speed profiles, metrics (comparison.json, report.html)",
     octoarm::app::CompareMain},
    {"fit", "the scenario fields that make the simulated arm move like the video's (fit.json, report.html)",
     octoarm::app::FitMain},
    {"run", "every stage on one or more sessions, with index.html over all of them", octoarm::app::RunMain},
    {"validate", "check a scenario file or a session folder and print the resolved values", octoarm::app::ValidateMain},
};

void PrintUsage(std::FILE* stream) {
  std::fprintf(stream,
               "octoarm %s: octopus arm videos against a simulated soft arm under the sensory feedback law\n"
               "(Wang et al., 2022).\n\n"
               "Usage: octoarm <command> [options]   (octoarm <command> --help for each)\n\nCommands:\n",
               octoarm::Version());
  for (const Command& command : kCommands) std::fprintf(stream, "  %-12s %s\n", command.name, command.summary);
  std::fprintf(stream,
               "\nEvery command takes --out DIR, --quiet and --log-level LEVEL.\n"
               "Exit status: 0 success, 1 bad input or failed run, 2 bad command line.\n\n"
               "Example:\n  octoarm run data/sessions --out runs/all\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres (reconstruction, fit) logs through glog; what it would report (a
  // search stopped by a failed simulation) the stages record themselves.
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (argc < 2) {
    PrintUsage(stderr);
    return octoarm::app::kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(stdout);
    return octoarm::app::kExitSuccess;
  }
  if (name == "--version" || name == "version") {
    std::printf("octoarm %s\n", octoarm::Version());
    return octoarm::app::kExitSuccess;
  }
  for (const Command& command : kCommands) {
    if (name == command.name) return command.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "error: unknown command '%s' (octoarm --help lists the commands)\n", name.c_str());
  return octoarm::app::kExitUsage;
}
