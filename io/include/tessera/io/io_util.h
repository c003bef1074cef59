// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Shared plumbing of the readers and writers: whole-file reading, line and token scanning with
/// line numbers, exact number parsing and shortest round-trip formatting (std::from_chars /
/// std::to_chars), gzip (zlib) and error messages of the form "file:line: what".
/// Everything here lives in tessera::io::detail: it is used by io/ and its tests, not a public API.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/common/mesh_data.h"

namespace tessera::io::detail {

/// Reads a whole file into memory. Throws InvalidInput "cannot open file 'path'" when it does not
/// exist, cannot be read, is a directory or a device (/dev/zero never ends); pipes are read.
/// An empty file gives an empty string (readers report it themselves).
std::string read_file(const std::string& path);

/// Writes `data` to `path` (binary, truncating). Throws InvalidInput when the file cannot be written.
void write_file(const std::string& path, std::string_view data);

/// True when `path` ends with `suffix`, ignoring ASCII case (".OBJ" matches ".obj").
bool ends_with_ci(std::string_view path, std::string_view suffix);

/// Lower-cased extension with its dot (".obj"); ".gz" files give the double extension (".inr.gz").
std::string lower_extension(const std::string& path);

/// Directory part of `path` with a trailing '/' ("" when the path has no directory).
std::string directory_of(const std::string& path);

/// `what` as one printable line for an error message: control bytes (from a quoted token of a
/// binary file: a NUL cut the printed message short, a CR or an escape sequence garbled the
/// terminal) are written \xNN, and the text is cut after 300 bytes ("...").
std::string printable(const std::string& what);
/// Throws InvalidInput "where:line: what" (line 0 omits the line), `what` made printable().
[[noreturn]] void fail(const std::string& where, std::size_t line, const std::string& what);
/// Throws InvalidInput "where: what", `what` made printable().
[[noreturn]] void fail(const std::string& where, const std::string& what);

/// True when `data` starts with the gzip magic bytes 1f 8b.
bool is_gzip(std::string_view data);
/// Compresses `data` into a gzip stream (zlib, default level).
std::string gzip_compress(std::string_view data);
/// Decompresses a gzip or zlib stream (concatenated gzip members are joined). Keeps at most
/// `max_out` bytes of output; the rest of the member that reaches `max_out` is still inflated (and
/// dropped) so that its CRC-32 and length are checked. A stream that ends cleanly early gives a
/// shorter result (the caller compares sizes); a corrupt stream (bad data or checksum), or one cut
/// anywhere before its trailer ends, throws InvalidInput "where: corrupt gzip data" / "truncated
/// gzip data". With `check_rest` false, inflation stops at `max_out` bytes, unchecked: a peek
/// (at a header) for a caller that inflates again with the checks.
std::string gunzip(std::string_view data, std::size_t max_out, const std::string& where, bool check_rest = true);

/// Line-by-line cursor over a text; strips a trailing '\r'; counts lines from 1.
class LineReader {
 public:
  /// \param text the whole text (must outlive the reader).
  explicit LineReader(std::string_view text) : text_(text) {}
  /// Next line (without its newline) into `line`; false at the end of the text.
  bool next(std::string_view& line);
  /// Number of the line last returned by next() (1-based).
  std::size_t line_number() const { return line_; }
  /// Byte offset just past the line last returned (start of the next line).
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Whitespace token cursor over a text with '#'-to-end-of-line comments, counting lines
/// (used by the token-stream formats: Medit, Gmsh, OFF).
class TokenReader {
 public:
  /// \param text the whole text (must outlive the reader); \param comments whether '#' starts a comment.
  explicit TokenReader(std::string_view text, bool comments = true) : text_(text), comments_(comments) {}
  /// Next token into `tok`; false at the end of the text.
  bool next(std::string_view& tok);
  /// Line of the token last returned (1-based), or of the end of the text.
  std::size_t line_number() const { return line_; }
  /// Skips the rest of the current line (up to its LF, or CR).
  void skip_line();

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  bool comments_;
};

/// Strips leading and trailing ASCII whitespace.
std::string_view trim(std::string_view s);
/// Splits `line` on ASCII whitespace into `out` (cleared first); returns out.size().
std::size_t split(std::string_view line, std::vector<std::string_view>& out);
/// ASCII lower-case copy.
std::string to_lower(std::string_view s);

/// Parses the whole token as a double (an optional leading '+' is allowed). False when the token
/// is not entirely a number. NaN and infinities parse (callers reject them with is_finite).
bool parse_double(std::string_view tok, double& out);
/// Parses the whole token as a signed 64-bit integer (an optional leading '+' is allowed).
bool parse_int64(std::string_view tok, std::int64_t& out);

/// Appends the shortest decimal form of `v` that reads back to exactly `v`.
void append_double(std::string& out, double v);
/// Appends a decimal integer.
void append_int(std::string& out, std::int64_t v);

/// Checks what every writer needs of a surface: finite vertices, vertex indices in range, and a
/// patches array that is empty or one per triangle. Throws InvalidInput "where: ..." otherwise.
void check_surface(const TriangleSurface& s, const std::string& where);
/// Same for a tet mesh: finite vertices, indices in range, tet_labels one per tet,
/// triangle_patches one per triangle (or empty when there are no triangles).
void check_tet_mesh(const TetMesh& m, const std::string& where);

/// Host byte order.
bool host_is_little_endian();

}  // namespace tessera::io::detail
