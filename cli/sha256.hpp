// SHA-256 of byte streams, over OpenSSL's libcrypto (EVP), for the batch
// record: the hash of each unit's input and of its calibration document.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace cli {

// An incremental hash: update() with the bytes in order, then hex() once.
// One object per stream; not thread safe, but objects are independent.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t n);
  // The digest as 64 lower-case hex digits; the object is spent afterwards.
  std::string hex();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// The hex digest of `bytes`.
std::string sha256_hex(const std::string& bytes);

// The hex digest of the file at `path`, read in 64 KiB chunks; false with
// *err ("PATH: cannot open: reason") when it cannot be read.
bool sha256_file(const std::string& path, std::string* hex, std::string* err);

}  // namespace cli
