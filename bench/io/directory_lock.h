#pragma once
// An exclusive lock on a directory, held by one process at a time: a run takes it on its study
// directory, so two runs never write one study. The lock is an flock(2) on DIR/.lock, which holds
// the holder's pid for the message of the run refused; the kernel releases it when the holder
// exits, however it exits (a kill leaves no stale lock).

#include <string>

namespace stobench {

class DirectoryLock {
 public:
  /// Takes the lock, creating the directory if needed; throws std::runtime_error naming the
  /// directory and the holder's pid if another process holds it (no waiting).
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace stobench
