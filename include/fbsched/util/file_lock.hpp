#pragma once
// An exclusive advisory lock held for a whole run (issue 13: two writers on one output must not both
// succeed). The lock is a file PATH.lock beside the output holding the holder's process id, locked with
// flock(2), so a killed holder releases it at once; the file is removed when the lock is released.
#include <string>

namespace fbsched::util {

class FileLock {
 public:
  // Takes the lock for `path` (the output it protects) or throws Error naming the holder's process id.
  explicit FileLock(const std::string& path);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace fbsched::util
