#include "run_folder.hpp"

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

}  // namespace compacta
