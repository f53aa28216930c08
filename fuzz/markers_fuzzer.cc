// Marker files in one layout (OCTOARM_FUZZ_DEEPLABCUT: the first line
// written before the input is the simple header, or DeepLabCut's scorer
// row): any bytes after it are either a marker table or one InputError.
#include "core/io/session_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* header = OCTOARM_FUZZ_DEEPLABCUT ? "scorer,octoarm,octoarm,octoarm\n" : "frame,marker,x_px,y_px\n";
  const std::string path = octoarm::fuzz::WriteInput(
      "markers.csv", std::string(header) + std::string(reinterpret_cast<const char*>(data), size));
  octoarm::fuzz::ExpectOnlyInputErrors([&] { octoarm::io::LoadMarkers(path); });
  return 0;
}
