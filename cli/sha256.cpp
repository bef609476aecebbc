// cli/sha256.hpp's hash over OpenSSL's libcrypto (EVP), natively; the
// wasm CLI's is Node's (wasm/cli_sha256_node.cpp).
#include "sha256.hpp"

#include <new>
#include <stdexcept>

#include <openssl/evp.h>

namespace cli {

struct Sha256::State {
  EVP_MD_CTX* ctx = nullptr;
  ~State() { EVP_MD_CTX_free(ctx); }
};

// libcrypto fails only on allocation: that is bad_alloc, as anywhere else.
Sha256::Sha256() : s_(new State) {
  s_->ctx = EVP_MD_CTX_new();
  if (!s_->ctx || EVP_DigestInit_ex(s_->ctx, EVP_sha256(), nullptr) != 1) throw std::bad_alloc();
}

Sha256::~Sha256() = default;

void Sha256::update(const void* data, std::size_t n) {
  if (n > 0 && EVP_DigestUpdate(s_->ctx, data, n) != 1) throw std::runtime_error("SHA-256 update failed");
}

std::string Sha256::hex() {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_DigestFinal_ex(s_->ctx, md, &len) != 1) throw std::runtime_error("SHA-256 final failed");
  static const char digits[] = "0123456789abcdef";
  std::string out(2 * len, '0');
  for (unsigned int i = 0; i < len; ++i) {
    out[2 * i] = digits[md[i] >> 4];
    out[2 * i + 1] = digits[md[i] & 15];
  }
  return out;
}

}  // namespace cli
