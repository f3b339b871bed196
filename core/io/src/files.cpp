#include "gripsim/io/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "gripsim/error.hpp"

namespace gripsim::io {
namespace {

namespace fs = std::filesystem;

std::string systemReason(int err) { return err != 0 ? std::generic_category().message(err) : "input/output error"; }

// Unique among the threads of this process; the pid separates processes.
std::string temporaryPath(const std::string& path) {
  static std::atomic<unsigned long> count{0};
  return path + "." + std::to_string(::getpid()) + "." + std::to_string(++count) + ".tmp";
}

bool syncToDisk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(path, "cannot create its folder: " + ec.message());
  const std::string tmp = temporaryPath(path);
  auto discard = [&] {
    std::error_code ignored;
    fs::remove(tmp, ignored);
  };
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "cannot write the file: " + systemReason(errno));
    errno = 0;
    try {
      write(out);
    } catch (...) {
      out.close();
      discard();
      throw;
    }
    int err = errno;  // the failed write's, when the stream went bad while writing
    if (out) {
      errno = 0;
      out.close();
      err = errno;
    }
    if (out.fail()) {
      out.close();
      discard();
      throw InputError(path, "writing failed: " + systemReason(err));
    }
  }
  if (!syncToDisk(tmp)) {
    const int err = errno;
    discard();
    throw InputError(path, "writing failed: " + systemReason(err));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    discard();
    throw InputError(path, "cannot replace the file: " + ec.message());
  }
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  writeFileAtomic(path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

void writeCsvRow(std::ostream& out, const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out << ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\r\n") == std::string::npos) {
      out << c;
      continue;
    }
    out << '"';
    for (const char ch : c) {
      if (ch == '"') out << '"';
      out << ch;
    }
    out << '"';
  }
  out << '\n';
}

}  // namespace gripsim::io
