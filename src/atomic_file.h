// Output files are written whole or not at all: a temporary file beside the target, flushed
// and checked, then renamed over it. A reader never sees a half-written file, and a full disk
// or a write error is reported instead of leaving a truncated one.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace rolldem {

// Throws std::runtime_error naming the path and the reason when any step fails, or when the
// path exists and is not a regular file (a folder, a device such as /dev/null).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Why files cannot be written into `folder` ("" when they can), found by writing and removing
// a probe file; `create`: make the folder (and its parents) first.
std::string unwritable_folder(const std::filesystem::path& folder, bool create);

}  // namespace rolldem
