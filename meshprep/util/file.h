// Whole-file reading and atomic writing.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace meshprep {

/// The bytes of `path`; throws InputError when it is missing or unreadable.
std::string read_file(const std::string& path);

/// Writes `bytes` to `path` through a temporary name in the same folder and a
/// rename, so that `path` is either the old file or the whole new one.
/// Throws InputError naming `path` when it cannot be written.
void write_file_atomic(const std::string& path, std::string_view bytes);

/// Several files that appear together: all are written to temporaries first,
/// then renamed; on any failure none of them is left behind.
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace meshprep
