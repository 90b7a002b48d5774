// Whole-file reads and writes with errors that name the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mocaplabel::io {

std::vector<std::uint8_t> read_file_bytes(const std::string& path);
void write_file_bytes(const std::string& path, const void* data, std::size_t size);

}  // namespace mocaplabel::io
