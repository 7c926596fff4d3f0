#include "vsonar/io/file_util.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vsonar::io {

Result<std::string> readFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Error{path + ": is a folder, not a file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open (" + std::strerror(errno) + ")"};
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return Error{path + ": read error"};
  return s.str();
}

namespace {

// All of `bytes` to fd, across short writes and signals.
bool writeAll(int fd, const std::string& bytes, std::string& why) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      why = std::strerror(errno);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// A stream, not a file: "-" (standard output), a FIFO, a terminal or another
// device (/dev/stdout, /dev/null): written straight through, never replaced.
Status writeStream(const std::string& path, const std::string& bytes) {
  const bool stdout_ = path == "-";
  const int fd = stdout_ ? STDOUT_FILENO : ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return Error{path + ": cannot open for writing (" + std::strerror(errno) + ")"};
  std::string why;
  const bool ok = writeAll(fd, bytes, why);
  if (!stdout_ && ::close(fd) != 0 && ok) why = std::strerror(errno);
  if (!ok || !why.empty()) return Error{path + ": write failed (" + why + ")"};
  return okStatus();
}

}  // namespace

Status writeFileAtomic(const std::string& path_in, const std::string& bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path_in == "-") return writeStream(path_in, bytes);
  const fs::file_status st = fs::status(path_in, ec);  // through links
  if (fs::is_fifo(st) || fs::is_character_file(st) || fs::is_block_file(st) || fs::is_socket(st))
    return writeStream(path_in, bytes);
  // A link is written through: its target gets the new file, the link stays.
  std::string path = path_in;
  fs::path p(path_in);
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    // Link by link (the last may dangle: then its target is created).
    const fs::path to = fs::read_symlink(p, ec);
    if (ec || hops == 40) return Error{path_in + ": cannot follow the link"};
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  path = p.string();
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    return Error{path + ": folder " + dir.string() + " does not exist"};
  std::string tmp = (dir / ("." + target.filename().string() + ".tmpXXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0)
    return Error{path + ": cannot create a temporary file (" + std::strerror(errno) + ")"};
  if (std::string why; !writeAll(fd, bytes, why)) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return Error{path + ": write failed (" + why + ")"};
  }
  // Files are created 0600 by mkstemp; give them the usual 0644 (less umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    return Error{path + ": flush failed (" + std::strerror(errno) + ")"};
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return Error{path + ": cannot move the finished file in place (" + why + ")"};
  }
  return okStatus();
}

}  // namespace vsonar::io
