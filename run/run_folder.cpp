#include "run_folder.hpp"

#include <cstdio>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace compacta {

namespace fs = std::filesystem;

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // releases the lock; the file stays (removing it would race)
}

bool FolderLock::acquire(const fs::path& dir, std::string& why) {
  const fs::path path = dir / kLockFile;
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    why = "cannot create " + path.string() + ": " + std::strerror(errno);
    return false;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    why = errno == EWOULDBLOCK ? "another compacta process is running in this folder (it holds " +
                                     path.string() + "); wait for it to end"
                               : "cannot lock " + path.string() + ": " + std::strerror(errno);
    close(fd);
    return false;
  }
  fd_ = fd;
  return true;
}

bool holds_no_run(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == kLockFile) continue;
    if (e.is_regular_file() && name.ends_with(".tmp")) continue;
    return false;
  }
  return true;
}

bool open_fresh_folder(const std::filesystem::path& dir, FolderLock& lock) {
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir)) {
    std::fprintf(stderr, "%s: --out names a file, not a folder\n", dir.c_str());
    return false;
  }
  std::filesystem::create_directories(dir);
  std::string why;
  if (!lock.acquire(dir, why)) {
    std::fprintf(stderr, "%s: %s\n", dir.c_str(), why.c_str());
    return false;
  }
  if (!holds_no_run(dir)) {
    std::fprintf(stderr,
                 "%s: output folder exists and is not empty; choose another --out or continue "
                 "it with --resume\n",
                 dir.c_str());
    return false;
  }
  return true;
}

}  // namespace compacta
