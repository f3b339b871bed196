// Two error channels (docs/design.md §Errors): InputError for bad user input, reported as
// "gripsim: error: <file>: <problem>" with exit code 2; GRIPSIM_DEMAND for our own invariants,
// always armed (never compiled out by NDEBUG, unlike assert), reported as an internal error.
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

// A parameter out of its range, named as its struct names it ("mu", "min_region_mm"): the
// caller says where the value came from ("--select-mu", "file.yaml:4: key 'mu'").
struct ParamProblem {
  std::string field;    // empty: no problem
  std::string problem;  // "must be in (0, 5], got 7"
  bool empty() const { return field.empty(); }
  std::string text() const { return field + " " + problem; }  // "mu must be in (0, 5], got 7"
};

// A broken invariant: the program's mistake, not the user's ("gripsim: internal error: ...",
// exit code 1; a campaign records it as the trial's error).
class InternalError : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

[[noreturn]] inline void failedDemand(const char* condition, const char* file, int line) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) + ": check failed: " + condition);
}

}  // namespace gripsim

// Checks one of our own invariants in every build type, like Drake's DRAKE_DEMAND.
#define GRIPSIM_DEMAND(condition) \
  ((condition) ? static_cast<void>(0) : ::gripsim::failedDemand(#condition, __FILE__, __LINE__))
