#include "meshprep/util/file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "meshprep/error.h"

namespace meshprep {

namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path, "cannot read its size");
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(data.data(), size)) throw InputError(path, "read failed");
  return data;
}

namespace {
std::string temp_name(const std::string& path) { return path + ".tmp-" + std::to_string(::getpid()); }

void write_raw(const std::string& tmp, const std::string& target, std::string_view bytes) {
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(target, std::string("cannot write: ") + std::strerror(errno));
  const bool ok = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw InputError(target, "write failed (disk full?)");
  }
}
}  // namespace

void write_file_atomic(const std::string& path, std::string_view bytes) {
  write_files_atomic({{path, std::string(bytes)}});
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temps;
  try {
    for (const auto& [path, bytes] : files) {
      temps.push_back(temp_name(path));
      write_raw(temps.back(), path, bytes);
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (std::rename(temps[i].c_str(), files[i].first.c_str()) != 0)
        throw InputError(files[i].first, std::string("cannot rename into place: ") + std::strerror(errno));
    }
  } catch (...) {
    for (const auto& t : temps) std::remove(t.c_str());
    throw;
  }
}

}  // namespace meshprep
