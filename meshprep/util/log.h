// Verbosity-filtered messages to stderr, shared by the libraries and the CLI.
#pragma once

#include <string>

namespace meshprep::log {

enum class Level { Quiet = 0, Normal = 1, Verbose = 2 };

void set_level(Level l);
Level level();

/// Progress and findings a user wants by default (hidden by -q).
void info(const std::string& msg);
/// Problems worth a look that do not stop the work (hidden by -q).
void warn(const std::string& msg);
/// Details for -v.
void debug(const std::string& msg);

}  // namespace meshprep::log
