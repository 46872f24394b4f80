// A run folder's guard (docs/formats.md, "Run folders"): an advisory lock on DIR/run.lock held
// for the whole of `compacta run` and `compacta run --resume`, so that two processes never
// write into one folder at once.
#pragma once

#include <filesystem>
#include <string>

namespace compacta {

inline constexpr const char* kLockFile = "run.lock";

class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  // Takes the lock of `dir` (which must exist) without waiting. False, with `why` set, when
  // another process holds it or the lock file cannot be made.
  bool acquire(const std::filesystem::path& dir, std::string& why);

 private:
  int fd_ = -1;
};

// True when `dir` holds nothing but what a run leaves before its first output: the lock file
// and temporary files of interrupted atomic writes (*.tmp).
bool holds_no_run(const std::filesystem::path& dir);

// Makes the folder of a fresh run and takes its lock: false, with the reason on stderr, when
// `dir` is a file, is locked by another process or already holds a run.
bool open_fresh_folder(const std::filesystem::path& dir, FolderLock& lock);

}  // namespace compacta
