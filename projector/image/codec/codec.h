// Image files through OpenImageIO, in a module loaded on first use.
//
// OpenImageIO's Debian build links some 260 libraries (GDAL, OpenCV,
// OpenVDB, DCMTK, ...), whose loading would delay every start of
// `panoprep`, also for commands that never touch an image
// (docs/architecture.md). Only this module links OpenImageIO;
// projector reaches it through the table below, dlopen'ed the first time an
// image is read or written.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace projector::codec {

enum class Pixel : int { U8 = 1, U16 = 2, Half = 3, Float = 4 };

struct Header {
  int width = 0, height = 0, channels = 0;
  int bytes_per_channel = 0;  ///< in the file
  std::string meta;           ///< the string attribute named by open()'s meta_key ("" when absent)
  std::string description;    ///< ImageDescription
};

struct WriteSpec {
  int width = 0, height = 0, channels = 0;
  Pixel file = Pixel::Float;  ///< what the file stores
  Pixel data = Pixel::Float;  ///< what `pixels` holds
  int alpha_channel = -1;
  bool unassociated_alpha = false;  ///< alpha is data: no (un)premultiplication
  std::vector<std::string> channel_names;
  std::vector<std::pair<std::string, std::string>> attributes;
};

struct Reader;

/// The module's table (the same compiler builds both sides).
struct Api {
  /// Opens `name`, or `size` bytes at `memory` (named `name` for the format)
  /// when memory is not null. Null and *error set on failure.
  Reader* (*open)(const std::string& name, const void* memory, std::size_t size, bool unassociated_alpha,
                  const std::string& meta_key, Header* header, std::string* error);
  /// All channels of the first subimage, converted to `as`.
  bool (*read)(Reader* r, Pixel as, void* pixels, std::string* error);
  void (*close)(Reader* r);
  /// Writes `path` (its extension picks the format, from `format_path`).
  /// false with *no_writer when no writer handles the extension.
  bool (*write)(const std::string& format_path, const std::string& path, const WriteSpec& spec, const void* pixels,
                bool* no_writer, std::string* error);
};

/// Loads the module (next to the executable, else where the build put it);
/// throws std::runtime_error naming each place looked in when it cannot.
const Api& api();

/// Writes `path` through a temporary beside it (same extension: it picks
/// the format), renamed into place, so a failure leaves nothing. Throws
/// meshprep::InputError(path, ...) naming `what` ("image", "depth map").
void write_file(const std::string& path, const WriteSpec& spec, const void* pixels, const std::string& what);

/// RAII for a Reader.
class Input {
 public:
  Input(const std::string& name, const void* memory, std::size_t size, bool unassociated_alpha,
        const std::string& meta_key, std::string* error)
      : r_(api().open(name, memory, size, unassociated_alpha, meta_key, &header_, error)) {}
  ~Input() {
    if (r_) api().close(r_);
  }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;
  explicit operator bool() const { return r_ != nullptr; }
  const Header& header() const { return header_; }
  bool read(Pixel as, void* pixels, std::string* error) { return api().read(r_, as, pixels, error); }

 private:
  Header header_;
  Reader* r_;
};

}  // namespace projector::codec
