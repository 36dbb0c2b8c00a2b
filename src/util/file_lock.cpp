#include "fbsched/util/file_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fbsched/util/error.hpp"

namespace fbsched::util {

FileLock::FileLock(const std::string& path) : lock_path_(path + ".lock") {
  // Open, lock, then check the file is still the one at the path: a holder that released and removed it
  // in between would leave us holding a lock on an unlinked file.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw Error(fmt::format("cannot create the lock file {}: {}", lock_path_, std::strerror(errno)));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw Error(
          fmt::format("{} is in use by another fbsched run (process {}, lock {})", path, holder, lock_path_));
    }
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) == 0 && ::stat(lock_path_.c_str(), &b) == 0 && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      // The process id is for other runs' messages only; failing to write it is not an error.
      [[maybe_unused]] const bool written =
          ::ftruncate(fd, 0) == 0 &&
          ::pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw Error(fmt::format("cannot take the lock {}", lock_path_));
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

}  // namespace fbsched::util
