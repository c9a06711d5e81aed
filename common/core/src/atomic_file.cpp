#include "cell/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace cell {

void write_file_atomically(const std::string& path, const std::string& contents, mode_t mode) {
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw AtomicWriteError(path + ": cannot create a temporary file beside it: " + std::strerror(errno));
  auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    throw AtomicWriteError(path + ": " + what + ": " + std::strerror(err));
  };
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t w = ::write(fd, contents.data() + done, contents.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int err = errno;
      ::close(fd);
      fail("cannot write the temporary file", err);
    }
    done += std::size_t(w);
  }
  if (::fchmod(fd, mode & 07777) != 0 || ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("cannot set the mode of or flush the temporary file", err);
  }
  if (::close(fd) != 0) fail("cannot close the temporary file", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot replace the file", errno);
  // make the rename itself durable
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (d >= 0) {
    ::fsync(d);
    ::close(d);
  }
}

}  // namespace cell
