// Helpers shared by the file codecs (io*.cpp): error construction and extension tests.
#pragma once

#include <saccade/host/io.hpp>

#include <filesystem>
#include <initializer_list>
#include <string>

namespace saccade::host::io_detail {

// "PATH: message" as a FileError.
[[noreturn]] inline void fail(const std::filesystem::path& path, const std::string& message) {
  throw FileError(path.string() + ": " + message);
}

// Lower-case extension without the dot ("png"), "" when there is none.
inline std::string extension(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

inline bool has_extension(const std::filesystem::path& path,
                          std::initializer_list<const char*> extensions) {
  const std::string e = extension(path);
  for (const char* x : extensions)
    if (e == x) return true;
  return false;
}

// Throws a FileError unless `path` names an existing regular file.
void require_readable(const std::filesystem::path& path);

// The whole file as bytes; FileError when it cannot be read.
std::string read_all(const std::filesystem::path& path);

// Copies the ABI's fixed-size NUL-terminated string field.
void copy_name(char* dst, size_t size, const std::string& src);

}  // namespace saccade::host::io_detail
