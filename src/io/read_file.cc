#include "io/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fastshade/error.h"

namespace fastshade::io {

std::string ReadWholeFile(const std::string& path) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting; it
  // is refused below with devices and sockets, whose reads could block or never end.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) throw Error(path + ": no such file");
    throw Error(path + ": cannot read: " + std::strerror(errno));
  }
  std::string data;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool directory = S_ISDIR(st.st_mode);
    ::close(fd);
    throw Error(path + (directory ? ": is a directory" : ": is not a regular file (a FIFO, device or socket)"));
  }
  if (st.st_size > 0) data.reserve(size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw Error(path + ": cannot read: " + std::strerror(err));
    }
    if (n == 0) break;
    data.append(buf, size_t(n));
  }
  ::close(fd);
  return data;
}

}  // namespace fastshade::io
