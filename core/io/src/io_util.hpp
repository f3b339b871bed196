// Private helpers of the input adapters: file checks and safe quoting of user text.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>
#include <system_error>

#include "gripsim/error.hpp"

namespace gripsim::io {

// A piece of user text for a message: at most 40 characters, non-printable bytes escaped.
inline std::string quoted(const std::string& s) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < 40; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (u >= 0x20 && u < 0x7f) {
      out += s[i];
    } else {
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  if (s.size() > 40) out += "...";
  return out + "'";
}

// Throws a one-line InputError unless path names an existing regular file.
inline void requireRegularFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "no such file");
  if (fs::is_directory(st)) throw InputError(path, "is a directory, not a file");
  if (!fs::is_regular_file(st)) throw InputError(path, "is not a regular file");
}

// Lower-case extension with its dot (".png"), or "" when there is none.
inline std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace gripsim::io
