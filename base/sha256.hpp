#pragma once
// SHA-256 digests as lowercase hex (OpenSSL libcrypto).
#include <string>
#include <string_view>

namespace scara {

std::string sha256_hex(std::string_view bytes);

}  // namespace scara
