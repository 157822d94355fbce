#include "core/sha256.h"

#include <openssl/evp.h>

#include <cstdio>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mfgp {

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw Error(ErrorKind::kIo, "", "SHA-256 digest failed");
  }
  std::string hex;
  char buf[3];
  for (unsigned int i = 0; i < length; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", digest[i]);
    hex += buf;
  }
  return hex;
}

std::string FileSha256(const std::string& path) { return Sha256Hex(ReadFile(path)); }

}  // namespace mfgp
