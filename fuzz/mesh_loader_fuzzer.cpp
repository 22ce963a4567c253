// libFuzzer target over every mesh loader: the first byte picks the format.
// Build: scripts/fuzz (clang, -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const meshprep::MeshFormat formats[] = {meshprep::MeshFormat::Glb, meshprep::MeshFormat::Gltf,
                                                 meshprep::MeshFormat::Obj, meshprep::MeshFormat::Ply,
                                                 meshprep::MeshFormat::Off, meshprep::MeshFormat::Stl};
  const auto format = formats[data[0] % 6];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    meshprep::read_mesh_from_memory(bytes, format, "/nonexistent/fuzz-input");
  } catch (const meshprep::InputError&) {
    // the expected way to refuse a bad file
  }
  // Any other exception escapes and libFuzzer reports it as a crash.
  return 0;
}
