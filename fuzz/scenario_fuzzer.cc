// Scenario files: any bytes are either a scenario or one InputError.
#include "core/io/scenario_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = octoarm::fuzz::WriteInput("scenario.json", std::string(reinterpret_cast<const char*>(data), size));
  octoarm::fuzz::ExpectOnlyInputErrors([&] { octoarm::io::LoadScenario(path); });
  return 0;
}
