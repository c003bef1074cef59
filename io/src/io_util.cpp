// SPDX-License-Identifier: MIT
#include "tessera/io/io_util.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <system_error>

#include "tessera/common/error.h"

namespace tessera::io::detail {

std::string read_file(const std::string& path) {
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type == std::filesystem::file_type::directory) throw InvalidInput("cannot open file '" + path + "': it is a directory");
  // A device never ends (/dev/zero, /dev/urandom: a NRRD 'data file' may name one): reading it
  // whole filled memory. Regular files and pipes are read.
  if (type == std::filesystem::file_type::character || type == std::filesystem::file_type::block ||
      type == std::filesystem::file_type::socket)
    throw InvalidInput("cannot open file '" + path + "': not a regular file (a device or socket)");
  // A C FILE* with one fread of the whole size: the fastest portable whole-file read.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InvalidInput("cannot open file '" + path + "'");
  std::string data;
  if (std::fseek(f.get(), 0, SEEK_END) == 0) {
    long size = std::ftell(f.get());
    if (size > 0 && std::fseek(f.get(), 0, SEEK_SET) == 0) {
      data.resize(static_cast<std::size_t>(size));
      std::size_t got = std::fread(data.data(), 1, data.size(), f.get());
      data.resize(got);
      if (got == static_cast<std::size_t>(size)) {
        // Files that grow or pipes: read whatever follows.
        char buf[1 << 16];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) data.append(buf, n);
        if (std::ferror(f.get())) throw InvalidInput("cannot read file '" + path + "'");
        return data;
      }
    }
    std::rewind(f.get());
  }
  data.clear();
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) data.append(buf, n);
  if (std::ferror(f.get())) throw InvalidInput("cannot read file '" + path + "' (is it a directory?)");
  return data;
}

void write_file(const std::string& path, std::string_view data) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw InvalidInput("cannot open file '" + path + "' for writing");
  if (!data.empty() && std::fwrite(data.data(), 1, data.size(), f.get()) != data.size())
    throw InvalidInput("cannot write file '" + path + "'");
  if (std::fclose(f.release()) != 0) throw InvalidInput("cannot write file '" + path + "'");
}

static char lower_char(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string to_lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = lower_char(c);
  return r;
}

bool ends_with_ci(std::string_view path, std::string_view suffix) {
  if (suffix.size() > path.size()) return false;
  std::string_view tail = path.substr(path.size() - suffix.size());
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (lower_char(tail[i]) != lower_char(suffix[i])) return false;
  return true;
}

std::string lower_extension(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  std::string name = to_lower(slash == std::string::npos ? path : path.substr(slash + 1));
  std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return "";
  std::string ext = name.substr(dot);
  if (ext == ".gz") {
    std::size_t dot2 = name.rfind('.', dot - 1);
    if (dot2 != std::string::npos && dot2 != 0) return name.substr(dot2);
  }
  return ext;
}

std::string directory_of(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string printable(const std::string& what) {
  constexpr std::size_t kMaxWhat = 300;
  std::string out;
  for (const char c : what) {
    if (out.size() >= kMaxWhat) return out + "...";
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

void fail(const std::string& where, std::size_t line, const std::string& what) {
  if (line == 0) throw InvalidInput(where + ": " + printable(what));
  throw InvalidInput(where + ":" + std::to_string(line) + ": " + printable(what));
}

void fail(const std::string& where, const std::string& what) { throw InvalidInput(where + ": " + printable(what)); }

bool is_gzip(std::string_view data) {
  return data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
         static_cast<unsigned char>(data[1]) == 0x8b;
}

std::string gzip_compress(std::string_view data) {
  z_stream zs{};
  // windowBits 15 + 16: gzip wrapper.
  if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw InternalError("zlib deflateInit2 failed");
  std::string out;
  out.resize(deflateBound(&zs, static_cast<uLong>(data.size())) + 64);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  int rc = deflate(&zs, Z_FINISH);
  std::size_t produced = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw InternalError("zlib deflate failed");
  out.resize(produced);
  return out;
}

std::string gunzip(std::string_view data, std::size_t max_out, const std::string& where, bool check_rest) {
  z_stream zs{};
  // windowBits 15 + 32: detect gzip or zlib headers automatically.
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw InternalError("zlib inflateInit2 failed");
  std::size_t in_pos = 0;
  constexpr std::size_t kChunk = std::numeric_limits<uInt>::max() / 2;
  auto refill = [&] {
    if (zs.avail_in == 0 && in_pos < data.size()) {
      const std::size_t n = std::min(kChunk, data.size() - in_pos);
      zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + in_pos));
      zs.avail_in = static_cast<uInt>(n);
      in_pos += n;
    }
  };
  auto input_done = [&] { return zs.avail_in == 0 && in_pos >= data.size(); };
  auto fail_z = [&](const char* what) {
    inflateEnd(&zs);
    fail(where, what);
  };
  std::string out;
  bool ended = false;
  while (out.size() < max_out) {
    refill();
    const std::size_t old = out.size();
    // Grow geometrically but never beyond max_out (a header may promise a huge size).
    std::size_t want = std::min<std::size_t>(max_out - old, std::max<std::size_t>(old, 1 << 16));
    want = std::min(want, kChunk);
    out.resize(old + want);
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + old);
    zs.avail_out = static_cast<uInt>(want);
    const int rc = inflate(&zs, Z_NO_FLUSH);
    out.resize(old + (want - zs.avail_out));
    if (rc == Z_STREAM_END) {
      // Concatenated gzip members: skip padding zeros, continue if another member follows.
      std::size_t rest_pos = in_pos - zs.avail_in;
      while (rest_pos < data.size() && data[rest_pos] == '\0') ++rest_pos;
      if (rest_pos + 2 <= data.size() && is_gzip(data.substr(rest_pos))) {
        inflateReset(&zs);
        zs.avail_in = 0;
        in_pos = rest_pos;
        continue;
      }
      ended = true;
      break;
    }
    if (rc == Z_BUF_ERROR) {
      if (input_done()) fail_z("truncated gzip data");
      continue;  // needs more output space
    }
    if (rc != Z_OK) fail_z("corrupt gzip data");
    if (input_done() && zs.avail_out != 0) fail_z("truncated gzip data");
  }
  if (!ended && check_rest) {
    // max_out was reached inside a member: inflate the rest of that member into scratch space
    // (not kept) up to its trailer, so that zlib checks its CRC-32 and length. Without this, a
    // flipped bit that still decodes, or a cut trailer, would give unchecked bytes silently.
    unsigned char scratch[1 << 14];
    while (true) {
      refill();
      zs.next_out = scratch;
      zs.avail_out = sizeof scratch;
      const int rc = inflate(&zs, Z_NO_FLUSH);
      if (rc == Z_STREAM_END) break;
      if (rc == Z_BUF_ERROR) {
        if (input_done()) fail_z("truncated gzip data");
        continue;
      }
      if (rc != Z_OK) fail_z("corrupt gzip data");
      if (input_done() && zs.avail_out != 0) fail_z("truncated gzip data");
    }
  }
  inflateEnd(&zs);
  return out;
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++line_;
  return true;
}

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

bool TokenReader::next(std::string_view& tok) {
  const std::size_t n = text_.size();
  while (pos_ < n) {
    char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (is_space(c)) {
      ++pos_;
    } else if (comments_ && c == '#') {
      while (pos_ < n && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;  // to the end of the line (LF or CR)
    } else {
      std::size_t start = pos_;
      while (pos_ < n && !is_space(text_[pos_]) && !(comments_ && text_[pos_] == '#')) ++pos_;
      tok = text_.substr(start, pos_ - start);
      return true;
    }
  }
  return false;
}

void TokenReader::skip_line() {
  // A lone CR ends a line too (classic Mac files): skipping to the next LF skipped the rest of
  // a CR-only OFF file ("truncated file: 0 of 6 vertices").
  while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
}

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::size_t split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    if (i >= n) break;
    std::size_t s = i;
    while (i < n && !is_space(line[i])) ++i;
    out.push_back(line.substr(s, i - s));
  }
  return out.size();
}

bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty() || tok[0] == '+' || tok[0] == ' ') return false;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  if (ec == std::errc::result_out_of_range) {
    // Overflow: an infinite value (callers reject it); underflow: keep the nearest value, zero.
    out = (tok.find_first_of("eE") != std::string_view::npos && tok.find("e-") == std::string_view::npos &&
           tok.find("E-") == std::string_view::npos)
              ? std::numeric_limits<double>::infinity()
              : 0.0;
    return p == tok.data() + tok.size();
  }
  return ec == std::errc() && p == tok.data() + tok.size();
}

bool parse_int64(std::string_view tok, std::int64_t& out) {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty() || tok[0] == '+') return false;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && p == tok.data() + tok.size();
}

void append_double(std::string& out, double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(p - buf));
}

void append_int(std::string& out, std::int64_t v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(p - buf));
}

void check_surface(const TriangleSurface& s, const std::string& where) {
  for (std::size_t i = 0; i < s.vertices.size(); ++i)
    if (!is_finite(s.vertices[i])) fail(where, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  const std::size_t nv = s.vertices.size();
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (Index v : s.triangles[t])
      if (v >= nv)
        fail(where, "triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) + " >= " +
                        std::to_string(nv) + " vertices");
  if (!s.patches.empty() && s.patches.size() != s.triangles.size())
    fail(where, "patches has " + std::to_string(s.patches.size()) + " entries for " +
                    std::to_string(s.triangles.size()) + " triangles");
}

void check_tet_mesh(const TetMesh& m, const std::string& where) {
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (!is_finite(m.vertices[i])) fail(where, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  const std::size_t nv = m.vertices.size();
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (Index v : m.tets[t])
      if (v >= nv)
        fail(where, "tetrahedron " + std::to_string(t) + " has vertex index " + std::to_string(v) + " >= " +
                        std::to_string(nv) + " vertices");
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (Index v : m.triangles[t])
      if (v >= nv)
        fail(where, "triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) + " >= " +
                        std::to_string(nv) + " vertices");
  if (m.tet_labels.size() != m.tets.size())
    fail(where, "tet_labels has " + std::to_string(m.tet_labels.size()) + " entries for " +
                    std::to_string(m.tets.size()) + " tetrahedra");
  if (m.triangle_patches.size() != m.triangles.size())
    fail(where, "triangle_patches has " + std::to_string(m.triangle_patches.size()) + " entries for " +
                    std::to_string(m.triangles.size()) + " triangles");
}

bool host_is_little_endian() { return std::endian::native == std::endian::little; }

}  // namespace tessera::io::detail
