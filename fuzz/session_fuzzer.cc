// session.json: any bytes are either a session or one InputError. The
// folder holds the files the seeds name (video.mp4, markers.csv), so the
// fuzzer also reaches the checks after the paths.
#include "core/io/session_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool files = [] {
    octoarm::fuzz::WriteInput("session/video.mp4", "not a video");
    octoarm::fuzz::WriteInput("session/markers.csv", "frame,marker,x_px,y_px\n0,0,1,2\n");
    return true;
  }();
  (void)files;
  octoarm::fuzz::WriteInput("session/session.json", std::string(reinterpret_cast<const char*>(data), size));
  const std::string folder = (octoarm::fuzz::Folder() / "session").string();
  octoarm::fuzz::ExpectOnlyInputErrors([&] { octoarm::io::LoadSession(folder); });
  return 0;
}
