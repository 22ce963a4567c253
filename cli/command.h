// The panoprep program is a thin front end: each command parses its flags
// into a library options struct and calls the library.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace panoprep::cli {

/// Exit codes (CONTRACT.md).
enum ExitCode : int { kOk = 0, kCheckFailed = 1, kUsage = 2, kInputError = 3, kInternal = 4 };

/// A usage problem found after parsing (a flag combination, a bad value).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A subcommand and what runs it once its flags are parsed.
struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};

/// Each command adds its subcommand to `app`.
Command add_info_command(CLI::App& app);
Command add_convert_command(CLI::App& app);
Command add_bake_depth_command(CLI::App& app);
Command add_bake_reference_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_silhouette_command(CLI::App& app);
Command add_score_command(CLI::App& app);
Command add_author_fallback_command(CLI::App& app);
Command add_clean_command(CLI::App& app);
Command add_decimate_command(CLI::App& app);
Command add_demo_command(CLI::App& app);
Command add_check_command(CLI::App& app);
Command add_merge_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_generate_sample_command(CLI::App& app);
Command add_preview_command(CLI::App& app);
Command add_advise_command(CLI::App& app);

/// -q / -v on a subcommand, applied to meshprep::log before it runs.
void add_verbosity_flags(CLI::App* sub);

/// Prints the warnings a reader or writer collected (hidden by -q).
void print_warnings(const std::vector<std::string>& warnings);

}  // namespace panoprep::cli
