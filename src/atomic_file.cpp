#include "atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace rolldem {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  const std::filesystem::path temporary =
      path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write " + path.string() + ": " + what + ": " + reason);
  };
  // Renaming over a device or a pipe would replace it (/dev/null, as root) instead of writing
  // to it.
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw std::runtime_error("cannot write " + path.string() +
                             ": not a regular file (refusing to replace it)");
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) fail("open");
  const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("write");
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("rename");
}

std::string unwritable_folder(const std::filesystem::path& folder, bool create) {
  const std::filesystem::path dir = folder.empty() ? "." : folder;
  std::error_code error;
  if (create) std::filesystem::create_directories(dir, error);
  if (error) return "cannot create " + dir.string() + ": " + error.message();
  if (!std::filesystem::is_directory(dir, error)) return dir.string() + " is not a folder";
  const std::filesystem::path probe = dir / (".rolldem-probe." + std::to_string(::getpid()));
  try {
    write_file_atomically(probe, "");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  std::filesystem::remove(probe, error);
  return {};
}

}  // namespace rolldem
