// Contour files (docs/design.md §Contract): one vertex per line, "x y" or "x,y" in mm; blank lines
// and '#' comments ignored; closed implicitly. Errors name the file and the line.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "io_util.hpp"

namespace gripsim::io {
namespace {

// Limits that keep a wrong file (a log, a binary, /dev/zero renamed) from eating memory or
// time: no outline a hand grasps needs more vertices, and no line of two numbers is longer.
constexpr size_t kMaxLineChars = 4096;
constexpr size_t kMaxVertices = 50000;

std::string lineTag(size_t line) { return "line " + std::to_string(line) + ": "; }

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && isBlank(s[b])) ++b;
  while (e > b && isBlank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// One coordinate; from_chars is locale-independent and rejects hex and trailing junk.
double parseNumber(const std::string& field, const std::string& source, size_t line) {
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (begin != end && *begin == '+') ++begin;
  // from_chars takes a '-' of its own: "+-2" would read as -2.
  if (begin != field.data() && begin != end && (*begin == '-' || *begin == '+'))
    throw InputError(source, lineTag(line) + quoted(field) + " is not a number");
  double value = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range)
    throw InputError(source, lineTag(line) + quoted(field) + " is not a finite number");
  if (ec != std::errc() || ptr != end || begin == end)
    throw InputError(source, lineTag(line) + quoted(field) + " is not a number");
  if (!std::isfinite(value))
    throw InputError(source, lineTag(line) + quoted(field) + " is not a finite number");
  return value;
}

// Splits "x y", "x,y" or "x, y" into its fields; anything else is reported with its count.
std::vector<std::string> splitFields(const std::string& data) {
  std::vector<std::string> fields;
  if (data.find(',') != std::string::npos) {
    size_t start = 0;
    while (true) {
      const size_t comma = data.find(',', start);
      fields.push_back(trim(data.substr(start, comma == std::string::npos ? std::string::npos
                                                                          : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return fields;
  }
  std::string field;
  for (char c : data) {
    if (isBlank(c)) {
      if (!field.empty()) fields.push_back(field), field.clear();
    } else {
      field += c;
    }
  }
  if (!field.empty()) fields.push_back(field);
  return fields;
}

Contour parseStream(std::istream& in, const std::string& source) {
  std::vector<Vec2> vertices;
  std::streambuf* buf = in.rdbuf();
  std::string text;
  size_t line = 0;
  bool done = false;
  while (!done) {
    // Read one line by hand so that an endless line stops at the limit instead of filling
    // memory, and binary bytes are caught before they reach a message.
    text.clear();
    ++line;
    int c;
    while ((c = buf->sbumpc()) != std::char_traits<char>::eof() && c != '\n') {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && u != '\t' && u != '\r') || u == 0x7f)
        throw InputError(source, lineTag(line) + "binary data (byte " + std::to_string(u) +
                                     "), not a contour text file");
      if (text.size() >= kMaxLineChars)
        throw InputError(source, lineTag(line) + "longer than " + std::to_string(kMaxLineChars) +
                                     " characters, not a contour file");
      text += static_cast<char>(c);
    }
    if (c == std::char_traits<char>::eof()) done = true;
    if (line == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // UTF-8 BOM
    const size_t hash = text.find('#');
    const std::string data = trim(hash == std::string::npos ? text : text.substr(0, hash));
    if (data.empty()) continue;
    const std::vector<std::string> fields = splitFields(data);
    if (fields.size() != 2)
      throw InputError(source, lineTag(line) + "expected two numbers \"x y\" or \"x,y\", found " +
                                   std::to_string(fields.size()) +
                                   (fields.size() == 1 ? " field in " : " fields in ") + quoted(data));
    for (const auto& f : fields)
      if (f.empty()) throw InputError(source, lineTag(line) + "empty field in " + quoted(data));
    if (vertices.size() >= kMaxVertices)
      throw InputError(source, lineTag(line) + "more than " + std::to_string(kMaxVertices) +
                                   " vertices; simplify the outline");
    const double x = parseNumber(fields[0], source, line);
    const double y = parseNumber(fields[1], source, line);
    vertices.emplace_back(x, y);
  }
  if (in.bad()) throw InputError(source, "read error after line " + std::to_string(line));
  if (vertices.empty()) throw InputError(source, "no vertices (empty contour file)");
  // Closed implicitly: a last vertex repeating the first is the closing one.
  if (vertices.size() > 1 && vertices.back() == vertices.front()) vertices.pop_back();
  return makeContour(std::move(vertices), source);
}

}  // namespace

Contour parseContourText(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parseStream(in, source);
}

Contour readContourFile(const std::string& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  return parseStream(in, path);
}

}  // namespace gripsim::io
