// .npy / .npz readers (NumPy NEP 1 format; ZIP per PKWARE APPNOTE 4.3, DEFLATE through zlib).
#include "perception/stereo/npy.h"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

std::vector<std::uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("npy: cannot open '" + path + "'");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>());
}

std::uint32_t Le(const std::vector<std::uint8_t>& b, size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | b[at + i];
  return v;
}

}  // namespace

cv::Mat ParseNpy(const std::vector<std::uint8_t>& b, const std::string& source) {
  static const char kMagic[] = "\x93NUMPY";
  if (b.size() < 10 || std::memcmp(b.data(), kMagic, 6) != 0) {
    throw Error("npy: '" + source + "' is not a .npy array (bad magic)");
  }
  const int major = b[6];
  if (major < 1 || major > 3) {
    throw Error("npy: '" + source + "' has unsupported version " + std::to_string(major));
  }
  const size_t len_bytes = major == 1 ? 2 : 4;
  if (b.size() < 8 + len_bytes) throw Error("npy: '" + source + "' is truncated in its header");
  const size_t header_len = Le(b, 8, static_cast<int>(len_bytes));
  const size_t data_at = 8 + len_bytes + header_len;
  if (data_at > b.size()) throw Error("npy: '" + source + "' is truncated in its header");
  const std::string header(b.begin() + 8 + len_bytes, b.begin() + data_at);

  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']*)'"))) {
    throw Error("npy: '" + source + "' header has no 'descr'");
  }
  const std::string descr = m[1];
  int type = -1;
  size_t elem = 0;
  if (descr == "<f4") type = CV_32F, elem = 4;
  else if (descr == "<f8") type = CV_64F, elem = 8;
  else if (descr == "|u1" || descr == "<u1") type = CV_8U, elem = 1;
  else if (descr == "<u2") type = CV_16U, elem = 2;
  else if (descr == "<i2") type = CV_16S, elem = 2;
  else if (descr == "<i4") type = CV_32S, elem = 4;
  else throw Error("npy: '" + source + "' has unsupported dtype '" + descr + "'");

  if (!std::regex_search(header, m, std::regex("'fortran_order'\\s*:\\s*(True|False)"))) {
    throw Error("npy: '" + source + "' header has no 'fortran_order'");
  }
  if (m[1] == "True") throw Error("npy: '" + source + "' is Fortran-ordered (unsupported)");
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)"))) {
    throw Error("npy: '" + source + "' header has no 'shape'");
  }
  std::vector<long long> shape;
  const std::string dims = m[1];
  const std::regex number("\\d+");
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), number);
       it != std::sregex_iterator(); ++it) {
    shape.push_back(std::stoll(it->str()));
  }
  if (shape.empty() || shape.size() > 2) {
    throw Error("npy: '" + source + "' has " + std::to_string(shape.size()) +
                " dimensions (expected 1 or 2)");
  }
  const long long rows = shape.size() == 2 ? shape[0] : 1;
  const long long cols = shape.back();
  if (rows <= 0 || cols <= 0 || rows > (1 << 24) || cols > (1 << 24)) {
    throw Error("npy: '" + source + "' has an empty or oversized shape");
  }
  const size_t need = static_cast<size_t>(rows * cols) * elem;
  if (b.size() - data_at < need) {
    throw Error("npy: '" + source + "' is truncated: " + std::to_string(b.size() - data_at) +
                " data bytes for " + std::to_string(need));
  }
  cv::Mat out(static_cast<int>(rows), static_cast<int>(cols), type);
  std::memcpy(out.data, b.data() + data_at, need);  // little-endian host (x86-64, aarch64)
  return out;
}

cv::Mat ReadNpy(const std::string& path) { return ParseNpy(ReadAll(path), path); }

cv::Mat ReadNpz(const std::string& path, const std::string& member) {
  const std::vector<std::uint8_t> b = ReadAll(path);
  // end of central directory: signature 0x06054b50 within the last 64 kB + 22 bytes
  if (b.size() < 22) throw Error("npz: '" + path + "' is not a ZIP archive (too short)");
  size_t eocd = std::string::npos;
  for (size_t i = b.size() - 22 + 1; i-- > 0 && b.size() - i <= 65557;) {
    if (Le(b, i, 4) == 0x06054b50) {
      eocd = i;
      break;
    }
  }
  if (eocd == std::string::npos) throw Error("npz: '" + path + "' is not a ZIP archive");
  const std::uint32_t entries = Le(b, eocd + 10, 2);
  size_t at = Le(b, eocd + 16, 4);
  std::vector<std::string> names;
  for (std::uint32_t e = 0; e < entries; ++e) {
    if (at + 46 > b.size() || Le(b, at, 4) != 0x02014b50) {
      throw Error("npz: '" + path + "' has a corrupt central directory");
    }
    const std::uint32_t method = Le(b, at + 10, 2);
    const std::uint32_t crc = Le(b, at + 16, 4);
    const std::uint32_t csize = Le(b, at + 20, 4), usize = Le(b, at + 24, 4);
    const std::uint32_t nlen = Le(b, at + 28, 2), xlen = Le(b, at + 30, 2),
                        clen = Le(b, at + 32, 2);
    const std::uint32_t local = Le(b, at + 42, 4);
    if (at + 46 + nlen > b.size()) throw Error("npz: '" + path + "' is truncated");
    const std::string name(b.begin() + at + 46, b.begin() + at + 46 + nlen);
    names.push_back(name);
    at += 46 + nlen + xlen + clen;
    if (!(member.empty() ? entries == 1 : name == member)) continue;

    if (csize == 0xffffffffu || usize == 0xffffffffu) {
      throw Error("npz: '" + path + "' member '" + name + "' is ZIP64 (unsupported)");
    }
    if (local + 30 > b.size() || Le(b, local, 4) != 0x04034b50) {
      throw Error("npz: '" + path + "' has a corrupt local header for '" + name + "'");
    }
    const size_t data = local + 30 + Le(b, local + 26, 2) + Le(b, local + 28, 2);
    if (data + csize > b.size()) {
      throw Error("npz: '" + path + "' is truncated in member '" + name + "'");
    }
    std::vector<std::uint8_t> raw(usize);
    if (method == 0) {
      if (csize != usize) throw Error("npz: '" + path + "' stored member sizes differ");
      std::memcpy(raw.data(), b.data() + data, usize);
    } else if (method == 8) {
      z_stream zs{};
      if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw Error("npz: zlib initialisation failed");
      zs.next_in = const_cast<Bytef*>(b.data() + data);
      zs.avail_in = csize;
      zs.next_out = raw.data();
      zs.avail_out = usize;
      const int rc = inflate(&zs, Z_FINISH);
      const uLong produced = zs.total_out;
      inflateEnd(&zs);
      if (rc != Z_STREAM_END || produced != usize) {
        throw Error("npz: '" + path + "' member '" + name + "' does not inflate (corrupt data)");
      }
    } else {
      throw Error("npz: '" + path + "' member '" + name + "' uses compression method " +
                  std::to_string(method) + " (only stored and DEFLATE are supported)");
    }
    if (crc32(0L, raw.data(), static_cast<uInt>(raw.size())) != crc) {
      throw Error("npz: '" + path + "' member '" + name + "' fails its CRC check");
    }
    return ParseNpy(raw, path + ":" + name);
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error("npz: '" + path + "' has no member '" +
              (member.empty() ? std::string("(the only one)") : member) + "' (members: " + list +
              ")");
}

}  // namespace cb::perception::stereo
