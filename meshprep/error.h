// Errors that cross the library boundary. The CLI maps them to exit codes:
// InputError -> 3 (a file is missing, unreadable or malformed), anything else
// that escapes -> 4 (internal error).
#pragma once

#include <stdexcept>
#include <string>

namespace meshprep {

/// A problem with an input file. `file()` names it, `what()` is the whole
/// message "FILE: PROBLEM" ready to print.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(std::move(file)), problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

}  // namespace meshprep
