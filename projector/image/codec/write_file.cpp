#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "meshprep/error.h"
#include "projector/image/codec/codec.h"

namespace projector::codec {

void write_file(const std::string& path, const WriteSpec& spec, const void* pixels, const std::string& what) {
  const std::filesystem::path p(path);
  const std::string tmp =
      (p.parent_path() / (p.stem().string() + ".tmp-" + std::to_string(::getpid()) + p.extension().string())).string();
  bool no_writer = false;
  std::string err;
  if (!api().write(path, tmp, spec, pixels, &no_writer, &err)) {
    if (no_writer) throw meshprep::InputError(path, "no image writer for this extension: " + err);
    std::remove(tmp.c_str());
    throw meshprep::InputError(path, "cannot write " + what + ": " + err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw meshprep::InputError(path, "cannot rename the " + what + " into place");
  }
}

}  // namespace projector::codec
