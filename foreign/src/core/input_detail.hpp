// Private helpers shared by the input stage's translation units (input.cpp, input_depth.cpp).
// Not part of the public API.
#pragma once
#include <cstdint>
#include <string>

namespace domus::input_detail {

// Throws domus::Error unless `path` names an existing regular file that this process can open
// for reading: existence (missing), format (a directory), permission (cannot be opened).
// Returns the file size [bytes].
std::uintmax_t require_readable_file(const std::string& path);

// Lower-cased extension of `path` including the dot (".pcd"), or "" when it has none.
std::string lower_extension(const std::string& path);

// A short printable excerpt of `text` for error messages (non-printable bytes escaped,
// at most `max_len` characters).
std::string excerpt(const std::string& text, std::size_t max_len = 40);

// Throws domus::Error unless the mesh file `path` is readable and, for the formats that
// declare their sizes (PLY: every element of its header; binary STL: its triangle count),
// complete: assimp reads a truncated file without complaint, its missing vertices at the
// origin and its missing faces degenerate (a mesh cut in half was learned as a half table).
// Format errors name the element where the data ends.
void check_mesh_file(const std::string& path);

}  // namespace domus::input_detail
