// The module: OpenImageIO behind projector::codec::Api.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <memory>

#include "projector/image/codec/codec.h"

namespace projector::codec {

struct Reader {
  std::unique_ptr<OIIO::Filesystem::IOMemReader> mem;
  std::unique_ptr<OIIO::ImageInput> in;
};

namespace {

OIIO::TypeDesc type_of(Pixel p) {
  switch (p) {
    case Pixel::U8:
      return OIIO::TypeDesc::UINT8;
    case Pixel::U16:
      return OIIO::TypeDesc::UINT16;
    case Pixel::Half:
      return OIIO::TypeDesc::HALF;
    case Pixel::Float:
      break;
  }
  return OIIO::TypeDesc::FLOAT;
}

Reader* open(const std::string& name, const void* memory, std::size_t size, bool unassociated_alpha,
             const std::string& meta_key, Header* header, std::string* error) {
  auto r = std::make_unique<Reader>();
  OIIO::ImageSpec config;
  if (unassociated_alpha) config.attribute("oiio:UnassociatedAlpha", 1);
  if (memory) {
    r->mem = std::make_unique<OIIO::Filesystem::IOMemReader>(memory, size);
    r->in = OIIO::ImageInput::open(name, &config, r->mem.get());
  } else {
    r->in = OIIO::ImageInput::open(name, &config);
  }
  if (!r->in) {
    *error = OIIO::geterror();
    return nullptr;
  }
  const OIIO::ImageSpec& spec = r->in->spec();
  header->width = spec.width;
  header->height = spec.height;
  header->channels = spec.nchannels;
  header->bytes_per_channel = int(spec.format.basesize());
  if (!meta_key.empty()) header->meta = spec.get_string_attribute(meta_key);
  header->description = spec.get_string_attribute("ImageDescription");
  return r.release();
}

bool read(Reader* r, Pixel as, void* pixels, std::string* error) {
  const OIIO::ImageSpec& spec = r->in->spec();
  if (r->in->read_image(0, 0, 0, spec.nchannels, type_of(as), pixels)) return true;
  *error = r->in->geterror();
  return false;
}

void close(Reader* r) { delete r; }

bool write(const std::string& format_path, const std::string& path, const WriteSpec& w, const void* pixels,
           bool* no_writer, std::string* error) {
  auto out = OIIO::ImageOutput::create(format_path);
  if (!out) {
    *no_writer = true;
    *error = OIIO::geterror();
    return false;
  }
  OIIO::ImageSpec spec(w.width, w.height, w.channels, type_of(w.file));
  if (w.alpha_channel >= 0) spec.alpha_channel = w.alpha_channel;
  if (!w.channel_names.empty()) spec.channelnames = w.channel_names;
  if (w.unassociated_alpha) spec.attribute("oiio:UnassociatedAlpha", 1);
  for (const auto& [k, v] : w.attributes) spec.attribute(k, v);
  if (!out->open(path, spec) || !out->write_image(type_of(w.data), pixels) || !out->close()) {
    *no_writer = false;
    *error = out->geterror();
    return false;
  }
  return true;
}

const Api kApi{open, read, close, write};

}  // namespace
}  // namespace projector::codec

extern "C" __attribute__((visibility("default"))) const projector::codec::Api* panoprep_codec_api() {
  return &projector::codec::kApi;
}
