#include "io/file_bytes.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel::io {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void fail(const std::string& path, const char* what) {
  throw FileFormatError(path + ": " + what + " (" + std::strerror(errno) + ")");
}

}  // namespace

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  errno = 0;
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) fail(path, "cannot open for reading");
  if (std::fseek(f.get(), 0, SEEK_END) != 0) fail(path, "cannot seek");
  long size = std::ftell(f.get());
  if (size < 0) fail(path, "cannot tell its size");
  std::rewind(f.get());
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (size > 0 && std::fread(bytes.data(), 1, bytes.size(), f.get()) != bytes.size()) fail(path, "cannot read");
  return bytes;
}

void write_file_bytes(const std::string& path, const void* data, std::size_t size) {
  errno = 0;
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) fail(path, "cannot open for writing");
  if (size > 0 && std::fwrite(data, 1, size, f.get()) != size) fail(path, "cannot write");
  if (std::fflush(f.get()) != 0) fail(path, "cannot write");
}

}  // namespace mocaplabel::io
