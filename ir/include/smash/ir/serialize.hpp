// A program as bytes and back: the body of smash's shader files (SmShader::save / load), a
// versioned, checksummed text format documented in docs/shader-files.md.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "smash/ir/program.hpp"

namespace smash::ir {

// 2: native kernels may follow the program; 3: a band_limit line (Program::band_limit). Version 1
// and 2 files are still read.
inline constexpr int shader_file_version = 3;

// The program's text: every field of Program, instructions by mnemonic, floats by their bits,
// names percent-encoded; then `kernels`, opaque blobs (native kernels: the JIT's cache entries,
// each verified by the JIT before it is linked), each as its size on a line and its bytes; and a
// last line with the SHA-256 of everything before it.
std::string write_program(const Program& p, const std::vector<std::string>& kernels = {});

// Reads what write_program wrote. Throws smash::Error naming `source` and what is wrong: not a
// shader file, a newer format version, a bad checksum, a malformed or out-of-range field, or a
// program the verifier rejects. Counts are checked against the bytes before anything is allocated.
// `kernels`, when given, receives the file's kernel blobs (none from a version 1 file).
Program read_program(std::string_view bytes, const std::string& source, std::vector<std::string>* kernels = nullptr);

}  // namespace smash::ir
