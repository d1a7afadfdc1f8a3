// The file primitives every writer and reader uses: atomic writes (temporary file, fsync, rename,
// fsync of the folder), synced appends, bounded reads, and same_file.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "tpg/io/files.hpp"

namespace tpg {
namespace {

// Writes all of `text` to `fd`, retrying short writes and EINTR; 0 or the errno of the failure.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  bool created = false;
  // On any failure the temporary file is removed (when this call created it) and the target is left
  // as it was.
  auto fail = [&](const std::string& what, int err) {
    if (created) ::unlink(tmp.c_str());
    throw FileError(fmt::format("cannot write {}: {}{}", path.string(), what, err ? ": " + std::string(std::strerror(err)) : ""));
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail("it is a directory", 0);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp.string(), errno);
  created = true;
  if (const int err = write_all(fd, text); err != 0) {
    ::close(fd);
    fail("writing " + tmp.string(), err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("fsync of " + tmp.string(), err);
  }
  if (::close(fd) != 0) fail("closing " + tmp.string(), errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("renaming " + tmp.string() + " over it", errno);
  created = false;
  sync_directory_of(path);
}

void sync_directory_of(const std::filesystem::path& path) {
  // The rename is durable only once the directory entry is: fsync the folder too. Filesystems that
  // cannot fsync a directory (EINVAL) are left alone; a real I/O error is reported.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err == EIO) throw FileError(fmt::format("cannot write {}: fsync of {}: {}", path.string(), dir.string(), std::strerror(err)));
}

void append_file_synced(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(fmt::format("cannot append to {}: {}", path.string(), std::strerror(errno)));
  if (const int err = write_all(fd, text); err != 0) {
    ::close(fd);
    throw FileError(fmt::format("cannot append to {}: {}", path.string(), std::strerror(err)));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw FileError(fmt::format("cannot append to {}: fsync: {}", path.string(), std::strerror(err)));
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  namespace fs = std::filesystem;
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(fmt::format("{}: cannot open ({})", path.string(), std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw FileError(fmt::format("{}: cannot read: it is a directory, not a file", path.string()));
  }
  // Read at most max_bytes + 1 whatever the file claims to be (/dev/zero, a FIFO, a growing file).
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw FileError(fmt::format("{}: cannot read ({})", path.string(), std::strerror(err)));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > max_bytes) {
      ::close(fd);
      throw FileError(fmt::format("{}: larger than the limit of {} bytes for this kind of file", path.string(), max_bytes));
    }
  }
  ::close(fd);
  return out;
}

}  // namespace tpg
