#include "granflow/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace granflow {

namespace fs = std::filesystem;

namespace {

std::string failed(const char* what, const fs::path& file, int err) {
  return std::string(what) + " " + file.string() + ": " + std::strerror(err);
}

}  // namespace

fs::path temporary_for(const fs::path& target) { return target.string() + ".tmp"; }

std::string sync_path(const fs::path& path, bool folder) {
  const int fd = ::open(path.empty() ? "." : path.c_str(), O_RDONLY | O_CLOEXEC | (folder ? O_DIRECTORY : 0));
  if (fd < 0) return failed("cannot open to sync", path, errno);
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  return rc != 0 && err != EINVAL ? failed("cannot sync", path, err) : std::string();
}

std::string replace_durably(const fs::path& temporary, const fs::path& target) {
  if (std::string why = sync_path(temporary); !why.empty()) {
    ::unlink(temporary.c_str());
    return why;
  }
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary.c_str());
    return failed("cannot replace", target, err);
  }
  return sync_path(target.parent_path(), true);
}

std::string write_durably(const fs::path& target, std::string_view text) {
  const fs::path tmp = temporary_for(target);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return failed("cannot create", tmp, errno);
  auto give_up = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return failed(what, target, err);
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return give_up("cannot write", w < 0 ? errno : EIO);
    done += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return failed("cannot write", target, err);
  }
  return replace_durably(tmp, target);
}

}  // namespace granflow
