// .npy / .npz readers (perception/stereo/npy.h) on files written here byte by byte, and on
// Middlebury 2014 Motorcycle's ground truth when python3-skimage is installed.
#include "perception/stereo/npy.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <string>
#include <vector>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A version-1 .npy image of `data` with the given header dict (padded to 64 bytes).
Bytes Npy(const std::string& dict, const void* data, size_t size) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  Bytes b = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0,
             static_cast<std::uint8_t>(header.size() & 0xff),
             static_cast<std::uint8_t>(header.size() >> 8)};
  b.insert(b.end(), header.begin(), header.end());
  const auto* p = static_cast<const std::uint8_t*>(data);
  b.insert(b.end(), p, p + size);
  return b;
}

void Put(Bytes& b, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// A one-member ZIP (APPNOTE 4.3: local header, data, central directory, end record).
Bytes Zip(const std::string& name, const Bytes& content, bool compress,
          bool corrupt_crc = false) {
  Bytes packed = content;
  if (compress) {
    z_stream zs{};
    deflateInit2(&zs, Z_BEST_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    packed.resize(deflateBound(&zs, content.size()));
    zs.next_in = const_cast<Bytef*>(content.data());
    zs.avail_in = static_cast<uInt>(content.size());
    zs.next_out = packed.data();
    zs.avail_out = static_cast<uInt>(packed.size());
    ::deflate(&zs, Z_FINISH);
    packed.resize(zs.total_out);
    deflateEnd(&zs);
  }
  std::uint32_t crc = crc32(0L, content.data(), static_cast<uInt>(content.size()));
  if (corrupt_crc) crc ^= 1;
  const std::uint32_t method = compress ? 8 : 0;
  Bytes z;
  Put(z, 0x04034b50, 4); Put(z, 20, 2); Put(z, 0, 2); Put(z, method, 2); Put(z, 0, 4);
  Put(z, crc, 4); Put(z, static_cast<std::uint32_t>(packed.size()), 4);
  Put(z, static_cast<std::uint32_t>(content.size()), 4);
  Put(z, static_cast<std::uint32_t>(name.size()), 2); Put(z, 0, 2);
  z.insert(z.end(), name.begin(), name.end());
  z.insert(z.end(), packed.begin(), packed.end());
  const std::uint32_t cd = static_cast<std::uint32_t>(z.size());
  Put(z, 0x02014b50, 4); Put(z, 20, 2); Put(z, 20, 2); Put(z, 0, 2); Put(z, method, 2);
  Put(z, 0, 4); Put(z, crc, 4); Put(z, static_cast<std::uint32_t>(packed.size()), 4);
  Put(z, static_cast<std::uint32_t>(content.size()), 4);
  Put(z, static_cast<std::uint32_t>(name.size()), 2); Put(z, 0, 2); Put(z, 0, 2); Put(z, 0, 2);
  Put(z, 0, 2); Put(z, 0, 4); Put(z, 0, 4);
  z.insert(z.end(), name.begin(), name.end());
  const std::uint32_t cd_size = static_cast<std::uint32_t>(z.size()) - cd;
  Put(z, 0x06054b50, 4); Put(z, 0, 2); Put(z, 0, 2); Put(z, 1, 2); Put(z, 1, 2);
  Put(z, cd_size, 4); Put(z, cd, 4); Put(z, 0, 2);
  return z;
}

std::string Write(const std::string& file, const Bytes& b) {
  const std::string path = (std::filesystem::temp_directory_path() / file).string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                              static_cast<std::streamsize>(b.size()));
  return path;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const float kValues[6] = {1.5f, -2.0f, 3.25f, NAN, INFINITY, 0.0f};

TEST(NpyTest, ReadsAFloatMatrix) {
  const Bytes b = Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", kValues,
                      sizeof kValues);
  const cv::Mat m = ParseNpy(b, "mem");
  ASSERT_EQ(m.type(), CV_32F);
  ASSERT_EQ(m.rows, 2);
  ASSERT_EQ(m.cols, 3);
  EXPECT_EQ(m.at<float>(0, 0), 1.5f);
  EXPECT_EQ(m.at<float>(0, 2), 3.25f);
  EXPECT_TRUE(std::isnan(m.at<float>(1, 0)));
  EXPECT_TRUE(std::isinf(m.at<float>(1, 1)));
  const std::uint16_t u[3] = {1, 65535, 7};
  const cv::Mat v = ParseNpy(
      Npy("{'descr': '<u2', 'fortran_order': False, 'shape': (3,), }", u, sizeof u), "mem");
  ASSERT_EQ(v.type(), CV_16U);
  EXPECT_EQ(v.cols, 3);
  EXPECT_EQ(v.at<std::uint16_t>(0, 1), 65535);
}

TEST(NpyTest, ReadsStoredAndDeflatedNpz) {
  const Bytes npy = Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
                        kValues, sizeof kValues);
  for (bool deflate : {false, true}) {
    const std::string path = Write(deflate ? "cb_npz_d.npz" : "cb_npz_s.npz",
                                   Zip("arr_0.npy", npy, deflate));
    const cv::Mat m = ReadNpz(path);
    ASSERT_EQ(m.size(), cv::Size(3, 2));
    EXPECT_EQ(m.at<float>(1, 2), 0.0f);
    EXPECT_EQ(m.at<float>(0, 1), -2.0f);
    EXPECT_EQ(ReadNpz(path, "arr_0.npy").at<float>(0, 0), 1.5f);
  }
}

TEST(NpyTest, BadFilesNameTheProblem) {
  const Bytes npy = Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
                        kValues, sizeof kValues);
  EXPECT_EQ(Message([] { ReadNpy("/nonexistent/a.npy"); }),
            "npy: cannot open '/nonexistent/a.npy'");
  EXPECT_EQ(Message([] { ParseNpy(Bytes{'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0}, "x"); }),
            "npy: 'x' is not a .npy array (bad magic)");
  EXPECT_EQ(Message([&] {
              ParseNpy(Npy("{'descr': '<c8', 'fortran_order': False, 'shape': (2,), }",
                           kValues, 16), "x");
            }),
            "npy: 'x' has unsupported dtype '<c8'");
  EXPECT_EQ(Message([&] {
              ParseNpy(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 1), }",
                           kValues, sizeof kValues), "x");
            }),
            "npy: 'x' has 3 dimensions (expected 1 or 2)");
  EXPECT_EQ(Message([&] {
              ParseNpy(Npy("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }",
                           kValues, sizeof kValues), "x");
            }),
            "npy: 'x' is Fortran-ordered (unsupported)");
  EXPECT_EQ(Message([&] {
              ParseNpy(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
                           kValues, 20), "x");
            }),
            "npy: 'x' is truncated: 20 data bytes for 24");
  const std::string bad_crc = Write("cb_npz_crc.npz", Zip("arr_0.npy", npy, true, true));
  EXPECT_EQ(Message([&] { ReadNpz(bad_crc); }),
            "npz: '" + bad_crc + "' member 'arr_0.npy' fails its CRC check");
  const std::string good = Write("cb_npz_good.npz", Zip("arr_0.npy", npy, true));
  EXPECT_EQ(Message([&] { ReadNpz(good, "disp.npy"); }),
            "npz: '" + good + "' has no member 'disp.npy' (members: arr_0.npy)");
  const std::string not_zip = Write("cb_npz_junk.npz", Bytes(100, 7));
  EXPECT_EQ(Message([&] { ReadNpz(not_zip); }), "npz: '" + not_zip + "' is not a ZIP archive");
  Bytes cut = Zip("arr_0.npy", npy, true);
  cut.erase(cut.begin() + 40, cut.begin() + 60);  // data lost, directory kept
  const std::string cut_path = Write("cb_npz_cut.npz", cut);
  EXPECT_NE(Message([&] { ReadNpz(cut_path); }).find("npz: '" + cut_path + "'"),
            std::string::npos);
}

TEST(NpyTest, ReadsMiddleburyMotorcycleGroundTruth) {
  const std::string path = "/usr/lib/python3/dist-packages/skimage/data/motorcycle_disp.npz";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << path << " is absent (Debian python3-skimage; scripts/setup.sh installs it)";
  }
  const cv::Mat d = ReadNpz(path);
  ASSERT_EQ(d.type(), CV_32F);
  EXPECT_EQ(d.rows, 500);
  EXPECT_EQ(d.cols, 741);
  int known = 0;
  double lo = 1e9, hi = -1e9;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      if (!std::isfinite(v)) continue;
      ++known;
      lo = std::min<double>(lo, v);
      hi = std::max<double>(hi, v);
    }
  // quarter-size Motorcycle disparities: about 7-60 px, with ~7 % unknown (occlusions)
  EXPECT_GT(known, 0.9 * d.total());
  EXPECT_LT(known, d.total());
  EXPECT_GT(lo, 5.0);
  EXPECT_LT(hi, 65.0);
}

}  // namespace
}  // namespace cb::perception::stereo
