#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "projector/image/codec/codec.h"

namespace projector::codec {

namespace {
constexpr const char* kModule = "libpanoprep_codec.so";
}

const Api& api() {
  static const Api* table = nullptr;
  static std::once_flag once;
  static std::string tried;
  std::call_once(once, [] {
    std::vector<std::string> candidates;
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back((exe.parent_path() / kModule).string());
#ifdef PANOPREP_CODEC_DIR
    candidates.push_back(std::string(PANOPREP_CODEC_DIR) + "/" + kModule);
#endif
    candidates.push_back(kModule);  // the library search path
    for (const std::string& c : candidates) {
      void* h = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        tried += "\n  " + c + ": " + dlerror();
        continue;
      }
      using Entry = const Api* (*)();
      if (auto entry = reinterpret_cast<Entry>(dlsym(h, "panoprep_codec_api"))) {
        table = entry();
        return;
      }
      tried += "\n  " + c + ": no panoprep_codec_api";
    }
  });
  if (!table) throw std::runtime_error(std::string("cannot load the image module ") + kModule + ":" + tried);
  return *table;
}

}  // namespace projector::codec
