#include "forager/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace forager {

bool WriteFileAtomic(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  const auto fail = [&](const std::string& what, int fd) {
    const int saved = errno;
    if (fd >= 0) close(fd);
    unlink(tmp.c_str());
    *error = "cannot write " + path + ": " + what + ": " + std::strerror(saved);
    return false;
  };
  int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail("open " + tmp, -1);
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write", fd);
    }
    done += static_cast<size_t>(n);
  }
  if (fsync(fd) != 0) return fail("fsync", fd);
  if (close(fd) != 0) return fail("close", -1);
  if (rename(tmp.c_str(), path.c_str()) != 0) return fail("rename " + tmp, -1);
  return true;
}

}  // namespace forager
