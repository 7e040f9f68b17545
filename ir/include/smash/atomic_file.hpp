// Files that appear whole or not at all: every file smash writes (EXR frames, PNG previews, kernel
// cache entries, shader files) goes through write_file_atomically.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace smash {

// Writes `bytes` to `path` so that `path` is either its previous file, untouched, or the complete
// new one, also after a crash, a full disk or a kill:
//  - the bytes go to a temporary file in the same directory, with a short name unique to this
//    process and call (".smash-<pid>-<n>.tmp", so a 255-byte target name still fits NAME_MAX);
//  - every write is checked, the file is fsync'ed, closed (checked) and its size read back;
//  - only then is it renamed over `path`, and the directory fsync'ed;
//  - on any failure the temporary is removed and smash::Error names `what`, the path, the cause
//    and the fix; SIGTERM, SIGINT, SIGHUP or SIGXFSZ (past the file size limit) while a write
//    is in flight remove the temporary too (where the host has left that signal's default
//    action), then end the process as the signal would. A program that ignores SIGXFSZ gets
//    the write's EFBIG as an Error instead.
// `mode` is the new file's permission bits (before the umask). Thread-safe.
void write_file_atomically(const std::string& path, std::string_view bytes, const char* what, unsigned mode = 0644);

// Reads a whole file; throws smash::Error (naming `what` and the path) when it cannot, or when the
// file holds more than `max_bytes`.
std::string read_file(const std::string& path, const char* what, size_t max_bytes);

}  // namespace smash
