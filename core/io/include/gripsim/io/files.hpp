// Writing output files: every file the tools write goes through writeFileAtomic, every CSV row
// through writeCsvRow.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace gripsim::io {

// Writes `bytes` to `path` through a temporary file beside it (unique per process and thread),
// flushed to disk and renamed over `path`, so that a killed run leaves the old file or the new
// one, never a truncated one. Creates missing parent folders. Throws InputError(path, reason)
// with the system's reason; no temporary file is left behind.
void writeFileAtomic(const std::string& path, const std::string& bytes);
// The same with the contents streamed by `write` (a large export); an exception thrown by
// `write` removes the temporary file and propagates.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write);

// One CSV row of already formatted cells: "," between them, "\n" after them, a cell quoted
// (RFC 4180: in double quotes, inner quotes doubled) only when it holds , " CR or LF.
void writeCsvRow(std::ostream& out, const std::vector<std::string>& cells);

}  // namespace gripsim::io
