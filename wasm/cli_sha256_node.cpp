// cli/sha256.hpp for the wasm CLI: the hash is Node's (node:crypto, OpenSSL
// inside Node), called synchronously from here, since Debian's Emscripten
// sysroot has no libcrypto. The native CLI's is cli/sha256.cpp; both give
// the same digest of the same bytes (js/test/cli-parity.test.mjs compares
// the batch summaries' input_sha256 column).
#include <emscripten.h>

#include <string>

#include "sha256.hpp"

// The hashes in progress live on the JS side, by number.
EM_JS(int, magcal_sha256_begin, (), {
  const hashes = Module.magcalHashes || (Module.magcalHashes = new Map());
  const id = (Module.magcalNextHash = (Module.magcalNextHash || 0) + 1);
  hashes.set(id, require('node:crypto').createHash('sha256'));
  return id;
});
EM_JS(void, magcal_sha256_update, (int id, const void* data, int n), {
  Module.magcalHashes.get(id).update(HEAPU8.subarray(data, data + n));
});
// Writes 64 hex digits (no terminator) at `out` and forgets the hash.
EM_JS(void, magcal_sha256_end, (int id, char* out), {
  const hex = Module.magcalHashes.get(id).digest('hex');
  Module.magcalHashes.delete(id);
  for (let i = 0; i < 64; i++) HEAPU8[out + i] = hex.charCodeAt(i);
});

namespace cli {

struct Sha256::State {
  int id = 0;
  bool done = false;
};

Sha256::Sha256() : s_(new State) { s_->id = magcal_sha256_begin(); }

Sha256::~Sha256() {
  if (!s_->done) {
    char ignored[64];
    magcal_sha256_end(s_->id, ignored);
  }
}

void Sha256::update(const void* data, std::size_t n) {
  // In pieces a JS int can hold (a wasm32 address space is smaller anyway).
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const std::size_t k = n < (std::size_t(1) << 30) ? n : (std::size_t(1) << 30);
    magcal_sha256_update(s_->id, p, static_cast<int>(k));
    p += k;
    n -= k;
  }
}

std::string Sha256::hex() {
  std::string out(64, '0');
  if (!s_->done) magcal_sha256_end(s_->id, out.data());
  s_->done = true;
  return out;
}

}  // namespace cli
