#pragma once
// Result files are written to a temporary name in the same folder, flushed, and renamed over the
// target, so a reader (or a resumed run) never sees half a file.
#include <filesystem>
#include <string_view>

namespace rlrepro {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);
std::string read_file(const std::filesystem::path& path);  // throws Error naming the path

}  // namespace rlrepro
