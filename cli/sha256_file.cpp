// The digest of a string and of a file, over whichever Sha256 the build has
// (cli/sha256.cpp natively, wasm/cli_sha256_node.cpp in the wasm CLI).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "sha256.hpp"

namespace cli {

std::string sha256_hex(const std::string& bytes) {
  Sha256 h;
  h.update(bytes.data(), bytes.size());
  return h.hex();
}

bool sha256_file(const std::string& path, std::string* hex, std::string* err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    *err = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  Sha256 h;
  std::vector<char> buf(1 << 16);
  std::size_t n;
  errno = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) h.update(buf.data(), n);
  const bool failed = std::ferror(f) != 0;
  const int e = errno;
  std::fclose(f);
  if (failed) {
    *err = path + ": cannot read: " + std::strerror(e ? e : EIO);
    return false;
  }
  *hex = h.hex();
  return true;
}

}  // namespace cli
