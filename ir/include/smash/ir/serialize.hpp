// A program as bytes and back: the body of smash's shader files (SmShader::save / load), a
// versioned, checksummed text format documented in docs/shader-files.md.
#pragma once

#include <string>
#include <string_view>

#include "smash/ir/program.hpp"

namespace smash::ir {

inline constexpr int shader_file_version = 1;

// The program's text: every field of Program, instructions by mnemonic, floats by their bits,
// names percent-encoded, and a last line with the SHA-256 of everything before it.
std::string write_program(const Program& p);

// Reads what write_program wrote. Throws smash::Error naming `source` and what is wrong: not a
// shader file, a newer format version, a bad checksum, a malformed or out-of-range field, or a
// program the verifier rejects. Counts are checked against the bytes before anything is allocated.
Program read_program(std::string_view bytes, const std::string& source);

}  // namespace smash::ir
