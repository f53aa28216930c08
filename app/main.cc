// `octoarm <command> ...`: git-style subcommands (SPEC.md). Built twice
// (app/CMakeLists.txt): `octoarm` runs the simulation commands itself and
// hands the video commands to `octoarm-video` beside it, which runs them all.

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#ifdef OCTOARM_VIDEO_COMMANDS
#include <glog/logging.h>
#endif

#include "app/cli.h"
#include "app/commands.h"
#include "core/io/interrupt.h"
#include "core/version.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);  // null: a video command, run by octoarm-video.
};

#ifdef OCTOARM_VIDEO_COMMANDS
#define OCTOARM_VIDEO(main) main
#else
#define OCTOARM_VIDEO(main) nullptr
#endif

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
    {"synth", "simulate a scenario and render it into a session folder with truth.json",
     OCTOARM_VIDEO(octoarm::app::SynthMain)},
    {"track", "track the arm's centerline in every frame of a session (tracking.json, overlay.mp4)",
     OCTOARM_VIDEO(octoarm::app::TrackMain)},
    {"reconstruct", "smooth arm, curvature, bend point and speed of a session (reconstruction.json)",
     OCTOARM_VIDEO(octoarm::app::ReconstructMain)},
    {"compare", "video against simulation: bend-speed profiles, metrics (comparison.json, report.html)",
     OCTOARM_VIDEO(octoarm::app::CompareMain)},
    {"fit", "the scenario fields that make the simulated arm move like the video's (fit.json, report.html)",
     OCTOARM_VIDEO(octoarm::app::FitMain)},
    {"run", "every stage on one or more sessions, with index.html over all of them",
     OCTOARM_VIDEO(octoarm::app::RunMain)},
    {"sweep", "simulate a scenario at every point of a grid over its fields (sweep.csv)", octoarm::app::SweepMain},
    {"index", "index.html over the session folders of a run's output folder (and its sweep.csv)",
     octoarm::app::IndexMain},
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

// glibc's allocator for the video commands, read when the process starts:
// image-sized buffers (a frame is about a megabyte) come from a heap that is
// kept (no mmap per buffer, no trimming), grows 64 MiB at a time and is
// backed by transparent huge pages, so the background estimate's and the
// frames' buffers do not fault their pages in 4 KiB at a time, again and
// again. 1.3-1.6x the frames/s of a short clip's tracking (docs/benchmarks.md)
// for 15-40 MiB more at the peak.
constexpr const char* kVideoMallocTunables =
    "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=268435456:glibc.malloc.trim_threshold=2147483647:"
    "glibc.malloc.top_pad=67108864";

// Replaces this process with octoarm-video (beside this executable) on the
// same arguments; returns only when that fails. A GLIBC_TUNABLES of the
// user's is left as it is.
int RunVideoCommand(char** argv) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path video = (error ? std::filesystem::path(argv[0]) : self).parent_path() / "octoarm-video";
  setenv("GLIBC_TUNABLES", kVideoMallocTunables, /*overwrite=*/0);
  execv(video.c_str(), argv);
  std::fprintf(stderr, "error: octoarm %s runs %s, which cannot be started (%s); build it beside octoarm\n", argv[1],
               video.c_str(), std::strerror(errno));
  return octoarm::app::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef OCTOARM_VIDEO_COMMANDS
  // Ceres (reconstruction, fit) logs through glog; what it would report (a
  // search stopped by a failed simulation) the stages record themselves.
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = google::GLOG_FATAL;
  // FFmpeg's own log lines ("moov atom not found") would stand beside the
  // one-line error that names the file; a user's setting wins.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
#endif
  // Ctrl-C and kill leave no temporary behind and exit 130 / 143.
  octoarm::io::InstallInterruptHandlers();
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
    if (name == command.name) return command.run ? command.run(argc - 1, argv + 1) : RunVideoCommand(argv);
  }
  std::fprintf(stderr, "error: unknown command '%s' (octoarm --help lists the commands)\n", name.c_str());
  return octoarm::app::kExitUsage;
}
