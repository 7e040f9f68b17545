// SHA-256 (libmd's), as lower-case hex: the keys and checksums of smash's files.
#pragma once

#include <string>
#include <string_view>

namespace smash {

std::string sha256_hex(std::string_view bytes);

}  // namespace smash
