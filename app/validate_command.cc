// `octoarm validate PATH`: reads a scenario file or a session folder with the
// same strict checks every other command applies, and prints what would be
// used, defaults filled in. Nothing is simulated or tracked.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/io/session_io.h"
#include "core/log/logging.h"

namespace octoarm::app {

int ValidateMain(int argc, char** argv) {
  CLI::App app("Check a scenario file or a session folder; print the resolved values as JSON.", "octoarm validate");
  CommonOptions common;
  std::string path;
  std::vector<std::string> overrides;
  bool write = false;
  app.add_option("path", path, "a scenario .json file or a session folder")->required();
  AddOverrideOption(app, overrides);
  app.add_flag("--write", write, "also write the resolved file (scenario.json or session.json) into --out");
  SetUpCommand(app, common, "octoarm validate data/scenarios/bend_formation.json --set control.mu_tilde=40");
  return RunCommand(app, common, argc, argv, [&] {
    nlohmann::json resolved;
    std::string file_name;
    if (!std::filesystem::exists(path)) throw InputError(path, "no such file or folder");
    if (std::filesystem::is_directory(path)) {
      if (!overrides.empty()) throw InputError("--set", "applies to scenarios, not to session folders");
      const Session session = io::LoadSession(path);
      if (session.markers) {
        const MarkerTable markers = io::LoadMarkers(*session.markers);
        log::Info("{}: {} marks of {} markers", *session.markers, markers.marks.size(), markers.marker_count);
        if (const std::string warning = io::MarkersWithoutArclength(session, markers); !warning.empty()) {
          log::Warning("{}", warning);
        }
      }
      if (session.simulation && std::filesystem::is_regular_file(*session.simulation)) {
        LoadScenarioFile(*session.simulation);
      }
      resolved = io::SessionToJson(session);
      file_name = "session.json";
    } else {
      resolved = ScenarioFileToJson(LoadScenarioFile(path, ParseOverrides(overrides)));
      file_name = "scenario.json";
    }
    std::printf("%s\n", resolved.dump(2).c_str());
    if (write) {
      const auto out = std::filesystem::path(common.out) / file_name;
      io::WriteFileAtomic(out, resolved.dump(2) + "\n");
      log::Info("wrote {}", out.string());
    }
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
