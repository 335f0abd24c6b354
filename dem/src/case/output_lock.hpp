// The lock of an output directory: one run at a time writes into it. An advisory lock (flock) on
// DIR/.fibrenet.lock, taken before anything in the directory is read or written and released
// by the kernel when the process ends, however it ends; the file holds the holder's process id.
#pragma once
#include <filesystem>

namespace fibredem {

class OutputLock {
 public:
  // Takes the lock, or throws Error naming the directory and the process that holds it.
  explicit OutputLock(const std::filesystem::path& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_;
};

}  // namespace fibredem
