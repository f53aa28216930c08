// `octoarm pursuit SIM_DIR`: the closest point's path of a moving-target
// simulation against a classical-pursuit and a motion-camouflage pursuer
// (simulation/pursuit.h), written as pursuit.json.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/stage_files.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "simulation/pursuit.h"

namespace octoarm::app {

int PursuitMain(int argc, char** argv) {
  CLI::App app(
      "Compare the path of the arm's closest point s_bar in a simulation with a moving target against two "
      "pursuers of the paper's App. C (a unicycle at the point's mean speed, from its start and heading): "
      "classical pursuit and motion camouflage; writes pursuit.json into --out.",
      "octoarm pursuit");
  CommonOptions common;
  std::string sim_dir;
  simulation::PursuitOptions options;
  app.add_option("sim_dir", sim_dir, "a folder with simulation.json (of a scenario with a point target)")->required();
  app.add_option("--chi", options.chi_per_s, "gain chi of both steering laws [1/s]")->capture_default_str();
  SetUpCommand(app, common,
               "octoarm simulate data/scenarios/moving_target.json --out runs/mt && octoarm pursuit runs/mt --out "
               "runs/mt");
  return RunCommand(app, common, argc, argv, [&] {
    const std::filesystem::path file = std::filesystem::path(sim_dir) / "simulation.json";
    if (!std::filesystem::exists(file)) throw InputError(sim_dir, "no simulation.json in this folder");
    const ArmTrajectory trajectory = io::LoadTrajectory(file.string());
    simulation::PursuitAnalysis analysis;
    try {
      analysis = simulation::AnalysePursuit(trajectory, options);
    } catch (const InputError& e) {
      throw InputError(file.string(), e.what());
    }
    const auto& cp = analysis.classical_agreement;
    const auto& mc = analysis.camouflage_agreement;
    log::Info(
        "pursuit: s_bar path {:.3f} m/s mean; classical pursuit mean {:.1f} mm, Frechet {:.1f} mm; motion "
        "camouflage mean {:.1f} mm, Frechet {:.1f} mm",
        analysis.speed_m_per_s, 1e3 * cp.mean_distance_m, 1e3 * cp.frechet_distance_m, 1e3 * mc.mean_distance_m,
        1e3 * mc.frechet_distance_m);
    const auto out = std::filesystem::path(common.out) / "pursuit.json";
    io::WriteJsonOutput(out, "pursuit", PursuitBody(analysis, options), {io::DescribeInput(file)});
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
