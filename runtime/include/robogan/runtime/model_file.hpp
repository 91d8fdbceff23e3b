// Reading a model file into a caller's buffer with plain POSIX calls (no stdio buffers, no
// allocation): size it first, provide a 16-byte aligned buffer, then read.
// C++17, built without exceptions and RTTI.
#pragma once

#include <cstddef>
#include <cstdint>

#include "robogan/runtime/status.hpp"

namespace robogan::runtime {

// Size of the file at `path` in bytes; kFileOpenFailed when it cannot be opened or is not a
// regular file, kFileTooLarge beyond kMaxModelBytes.
Status model_file_size(const char* path, std::size_t* bytes);

// Reads the whole file into buffer[0 .. *bytes); kFileTooLarge when it exceeds `capacity`.
Status read_model_file(const char* path, std::uint8_t* buffer, std::size_t capacity, std::size_t* bytes);

}  // namespace robogan::runtime
