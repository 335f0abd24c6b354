#include "case/output_lock.hpp"
#include "fibredem/types.hpp"
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <string>
#include <sys/file.h>
#include <unistd.h>

namespace fibredem {

OutputLock::OutputLock(const std::filesystem::path& dir) {
  const std::string path = (dir / ".fibrenet.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw Error(fmt::format("cannot create the lock {} of the output directory: {}", path,
                            std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    char holder[32] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    if (e == EWOULDBLOCK)
      throw Error(
          fmt::format("the output directory {} is in use by another run (process {}); "
                      "nothing in it was touched: wait for that run or give another "
                      "--output",
                      dir.string(), n > 0 ? std::string(holder, strcspn(holder, "\n")) : "?"));
    throw Error(fmt::format("cannot lock {}: {}", path, std::strerror(e)));
  }
  const std::string pid = fmt::format("{}\n", ::getpid());
  // The process id is for the message above only: failing to record it is no reason to stop.
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
}

OutputLock::~OutputLock() { ::close(fd_); }

}  // namespace fibredem
