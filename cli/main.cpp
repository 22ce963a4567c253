// panoprep: prepares film-density environments for spherical multi-projection.

#include <cstdio>
#include <iostream>
#include <limits>

#include "cli/command.h"
#include "meshprep/error.h"
#include "meshprep/util/log.h"
#include "meshprep/util/memory.h"

namespace panoprep::cli {

void add_verbosity_flags(CLI::App* sub) {
  sub->add_flag_callback(
      "-q,--quiet", [] { meshprep::log::set_level(meshprep::log::Level::Quiet); }, "Only errors and results");
  sub->add_flag_callback(
      "-v,--verbose", [] { meshprep::log::set_level(meshprep::log::Level::Verbose); }, "More detail");
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) meshprep::log::warn(w);
}

}  // namespace panoprep::cli

int main(int argc, char** argv) {
  using namespace panoprep::cli;
  meshprep::use_large_pages(argv);  // page faults were a third of the time of `clean` on 1.4 M faces
  CLI::App app{
      "panoprep: prepares film-density 3D environments for spherical multi-projection in VR,\n"
      "and previews and scores the result."};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", "panoprep 0.1.0");
  add_verbosity_flags(&app);
  const std::vector<Command> commands = {add_info_command(app),
                                         add_convert_command(app),
                                         add_clean_command(app),
                                         add_decimate_command(app),
                                         add_bake_depth_command(app),
                                         add_bake_reference_command(app),
                                         add_render_command(app),
                                         add_silhouette_command(app),
                                         add_score_command(app),
                                         add_author_fallback_command(app),
                                         add_generate_sample_command(app),
                                         add_demo_command(app),
                                         add_check_command(app),
                                         add_merge_command(app),
                                         add_sweep_command(app),
                                         add_preview_command(app),
                                         add_advise_command(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }
  try {
    for (const Command& c : commands)
      if (c.sub->parsed()) return c.run();
    return kUsage;
  } catch (const meshprep::InputError& e) {
    std::fprintf(stderr, "panoprep: error: %s\n", e.what());
    return kInputError;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "panoprep: usage error: %s\n", e.what());
    return kUsage;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "panoprep: internal error: out of memory\n");
    return kInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "panoprep: internal error: %s\n", e.what());
    return kInternal;
  }
}
