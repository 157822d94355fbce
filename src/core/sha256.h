// SHA-256 of files, for the provenance of trained models (OpenSSL's EVP digest).
#pragma once

#include <string>

namespace mfgp {

// Lower-case hex digest of the bytes; of a file's contents (Error(kIo) when unreadable).
std::string Sha256Hex(const std::string& bytes);
std::string FileSha256(const std::string& path);

}  // namespace mfgp
