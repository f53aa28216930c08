#include "core/io/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace octoarm::io {
namespace {

// Fixed slots, since a signal handler may neither allocate nor lock: a slot
// is claimed by a writer thread (kFree -> kWriting), filled, then published
// (kReady); the handler reads only published slots.
enum SlotState : int { kFree, kWriting, kReady };
constexpr std::size_t kMaxPath = 4096;
struct Slot {
  std::atomic<int> state{kFree};
  char path[kMaxPath];
};
Slot slots[kMaxPendingFiles];
std::atomic<long> next_name{0};

void WriteAll(const char* text) {
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t n = write(STDERR_FILENO, text, left);
    if (n <= 0) return;
    text += n;
    left -= static_cast<std::size_t>(n);
  }
}

extern "C" void OnInterrupt(int signal_number) {
  for (Slot& slot : slots) {
    if (slot.state.load(std::memory_order_acquire) == kReady) unlink(slot.path);
  }
  WriteAll(signal_number == SIGINT ? "\ninterrupted (SIGINT): finished outputs are kept; run again to resume\n"
                                   : "\ninterrupted (SIGTERM): finished outputs are kept; run again to resume\n");
  _exit(128 + signal_number);
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  // One handler at a time: a second signal waits until the first has exited.
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

PendingFile::PendingFile(const std::filesystem::path& folder, const std::string& name) {
  const std::filesystem::path named(name);
  std::string temporary = ".";
  temporary += named.stem().string();
  temporary += '.';
  temporary += std::to_string(getpid());
  temporary += '-';
  temporary += std::to_string(next_name.fetch_add(1));
  temporary += ".tmp";
  temporary += named.extension().string();
  path_ = (folder / temporary).string();
  if (path_.size() >= kMaxPath) return;
  for (int i = 0; i < kMaxPendingFiles; ++i) {
    int expected = kFree;
    if (!slots[i].state.compare_exchange_strong(expected, kWriting, std::memory_order_acquire)) continue;
    std::memcpy(slots[i].path, path_.c_str(), path_.size() + 1);
    slots[i].state.store(kReady, std::memory_order_release);
    slot_ = i;
    return;
  }
}

PendingFile::~PendingFile() {
  if (slot_ >= 0) slots[slot_].state.store(kFree, std::memory_order_release);
}

}  // namespace octoarm::io
