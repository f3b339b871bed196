// Two error channels (style note 6): InputError for bad user input, reported as
// "gripsim: error: <file>: <problem>" with exit code 2; assert() for our own invariants.
#pragma once

#include <stdexcept>
#include <string>

namespace gripsim {

class InputError : public std::runtime_error {
public:
  // source: the file (or built-in shape name, or option) the problem is in.
  InputError(std::string source, std::string problem)
      : std::runtime_error(source + ": " + problem), source_(std::move(source)),
        problem_(std::move(problem)) {}
  const std::string& source() const { return source_; }
  const std::string& problem() const { return problem_; }

private:
  std::string source_;
  std::string problem_;
};

}  // namespace gripsim
