#pragma once
// Ctrl-C and `kill` during a run: every output is written to a temporary
// beside its final name and renamed when whole (WriteFileAtomic, the
// overlay video), so an interruption can only leave temporaries behind.
// The handlers installed here remove those that are pending and end the
// process with 128 + the signal (130 for SIGINT, 143 for SIGTERM); the
// outputs finished before stay intact, and `run` resumes from them.
//
//   io::InstallInterruptHandlers();                  // once, in main
//   io::PendingFile pending(folder, "overlay.mp4");  // a fresh temporary name
//   ... write pending.path(), rename it over folder/overlay.mp4 ...

#include <filesystem>
#include <string>

namespace octoarm::io {

// Installs the SIGINT and SIGTERM handlers (idempotent).
void InstallInterruptHandlers();

inline constexpr int kMaxPendingFiles = 64;

// A temporary file name beside `folder`/`name` that no other writer uses,
// hidden and keeping the extension (".name.<pid>-<n>.tmp.ext": a video
// writer picks its container by it); an interruption removes the file
// while this object lives. It neither creates nor removes the file itself.
// At most kMaxPendingFiles register at once (beyond that a file is not
// registered and an interruption may leave it).
class PendingFile {
 public:
  PendingFile(const std::filesystem::path& folder, const std::string& name);
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

}  // namespace octoarm::io
