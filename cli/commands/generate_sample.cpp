// panoprep sample OUT_DIR [--detail D] [--seed S] [--reference-width W] [--force]
#include <cstdio>

#include "cli/command.h"
#include "samples/sample_scene.h"

namespace panoprep::cli {

Command add_generate_sample_command(CLI::App& app) {
  struct Opts {
    std::string dir;
    samples::SampleOptions sample;
    bool force = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("sample", "Writes the bundled sample plaza (meshes, layout, art-drop manifest)");
  sub->add_option("OUT_DIR", o->dir, "Folder to write into")->required();
  sub->add_option("--detail", o->sample.detail, "Tessellation (1: ~1.3M triangles)")
      ->capture_default_str()
      ->check(CLI::Range(0.005, 4.0));
  sub->add_option("--seed", o->sample.seed, "Noise seed")->capture_default_str();
  sub->add_option("--reference-width", o->sample.reference_width,
                  "Width of the probes' reference images baked from the dense mesh (0: none, and no score budgets)")
      ->capture_default_str()
      ->check(CLI::Range(0, 16384));
  sub->add_flag("--force", o->force, "Rewrite even if an up-to-date copy exists");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            const samples::SampleFiles f = samples::write_sample(o->dir, o->sample, o->force);
            std::printf("dense:    %s\nsimple:   %s\nlayout:   %s\nmanifest: %s\n", f.dense.c_str(), f.simple.c_str(),
                        f.layout.c_str(), f.manifest.c_str());
            return kOk;
          }};
}

}  // namespace panoprep::cli
