// `--set` and `--sweep`: the input's first line is a --set text applied to
// a valid scenario (every field of it, so paths reach real values), its
// second a --sweep text. Each is either accepted or one InputError; an
// accepted override then parses as a scenario or fails with one.
#include <sstream>

#include "app/cli.h"
#include "core/io/json_reader.h"
#include "core/io/overrides.h"
#include "core/io/scenario_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace octoarm;
  static const nlohmann::json base = [] {
    Scenario scenario;
    scenario.target = TargetParameters{};
    scenario.target->position_m = {0.1, 0.1};
    scenario.obstacles.push_back({{0.1, -0.1}, 0.02});
    scenario.initial.curvature = {{0.0, 1.0}, {0.2, 2.0}};
    return io::ScenarioToJson(scenario);
  }();
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::string set_text, sweep_text;
  std::getline(lines, set_text);
  std::getline(lines, sweep_text);
  fuzz::ExpectOnlyInputErrors([&] {
    nlohmann::json document = base;
    io::JsonSource source{"scenario.json", {}};
    io::ApplyOverrides({io::ParseOverride(set_text)}, document, source);
    io::ParseScenario(document, source);
  });
  fuzz::ExpectOnlyInputErrors([&] { app::ParseSweep(sweep_text); });
  return 0;
}
