// Feature files (feature_file.h): CSV and NPY with the layout in a header.
#include "perception/recognition/features/feature_file.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "cell/error.h"

namespace cb::perception::recognition {

namespace {
constexpr const char* kMagic = "# clothbench-features";
constexpr int kVersion = 1;

bool EndsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::string HeaderLines(const FeatureLayout& layout) {
  return std::string(kMagic) + " " + std::to_string(kVersion) + " layout=" + layout.ToString() +
         "\n" + Join(FeatureColumns(layout)) + "\n";
}

// Parses the two header lines; returns the layout (checked against `expected`).
FeatureLayout ParseHeader(const std::string& path, std::istream& in, const FeatureLayout& expected) {
  std::string line;
  if (!std::getline(in, line) || line.rfind(kMagic, 0) != 0)
    throw Error("feature file " + path + ": missing the header line '" + kMagic + " " +
                std::to_string(kVersion) + " layout=...'");
  std::istringstream ss(line.substr(std::strlen(kMagic)));
  int version = 0;
  std::string layout_field;
  if (!(ss >> version >> layout_field) || layout_field.rfind("layout=", 0) != 0)
    throw Error("feature file " + path + ": malformed header line '" + line + "'");
  if (version != kVersion)
    throw Error("feature file " + path + ": version " + std::to_string(version) +
                " is not supported (this build reads " + std::to_string(kVersion) + ")");
  FeatureLayout layout;
  try {
    layout = FeatureLayout::Parse(layout_field.substr(7));
  } catch (const Error& e) {
    throw Error("feature file " + path + ": " + e.what());
  }
  if (!expected.blocks.empty() && !(layout == expected))
    throw Error("feature file " + path + ": layout " + layout.ToString() + " (dimension " +
                std::to_string(layout.Dimension()) + ") but expected " + expected.ToString() +
                " (dimension " + std::to_string(expected.Dimension()) + ")");
  if (!std::getline(in, line) || line != Join(FeatureColumns(layout)))
    throw Error("feature file " + path + ": the column line does not name the columns of layout " +
                layout.ToString());
  return layout;
}

void CheckTable(const std::string& path, const FeatureTable& t) {
  const size_t n = t.items.size();
  if (t.categories.size() != n || t.configurations.size() != n ||
      static_cast<size_t>(t.values.rows()) != n || t.values.cols() != t.layout.Dimension())
    throw Error("feature file " + path + ": the table's sizes disagree with its layout " +
                t.layout.ToString());
}
}  // namespace

std::vector<std::string> FeatureColumns(const FeatureLayout& layout) {
  std::vector<std::string> c = {"item", "category", "configuration"};
  for (const FeatureBlock& b : layout.blocks)
    for (int i = 0; i < b.dimension; ++i) c.push_back(b.name + "_" + std::to_string(i));
  return c;
}

void WriteFeatureTable(const std::string& path, const FeatureTable& t) {
  CheckTable(path, t);
  const int d = t.layout.Dimension();
  if (EndsWith(path, ".csv")) {
    std::ofstream f(path);
    if (!f) throw Error("feature file " + path + ": cannot open for writing");
    f << HeaderLines(t.layout);
    char buf[32];
    for (int r = 0; r < t.Rows(); ++r) {
      f << t.items[r] << ',' << t.categories[r] << ',' << t.configurations[r];
      for (int j = 0; j < d; ++j) {
        std::snprintf(buf, sizeof buf, ",%.17g", t.values(r, j));
        f << buf;
      }
      f << '\n';
    }
    if (!f) throw Error("feature file " + path + ": write failed");
    return;
  }
  if (!EndsWith(path, ".npy"))
    throw Error("feature file " + path + ": unknown extension (use .csv or .npy)");
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                     std::to_string(t.Rows()) + ", " + std::to_string(3 + d) + "), }";
  const size_t unpadded = 10 + dict.size() + 1;  // magic(6) version(2) len(2) dict '\n'
  dict += std::string((64 - unpadded % 64) % 64, ' ') + "\n";
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error("feature file " + path + ": cannot open for writing");
  f.write("\x93NUMPY\x01\x00", 8);
  const uint16_t len = static_cast<uint16_t>(dict.size());
  const char le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  f.write(le, 2);
  f.write(dict.data(), static_cast<std::streamsize>(dict.size()));
  for (int r = 0; r < t.Rows(); ++r) {
    double row[3] = {double(t.items[r]), double(t.categories[r]), double(t.configurations[r])};
    f.write(reinterpret_cast<const char*>(row), sizeof row);  // x86/ARM little-endian
    for (int j = 0; j < d; ++j) {
      const double v = t.values(r, j);
      f.write(reinterpret_cast<const char*>(&v), sizeof v);
    }
  }
  if (!f) throw Error("feature file " + path + ": write failed");
  std::ofstream h(path + ".header");
  h << HeaderLines(t.layout);
  if (!h) throw Error("feature file " + path + ".header: write failed");
}

FeatureTable ReadFeatureTable(const std::string& path, const FeatureLayout& expected) {
  FeatureTable t;
  if (EndsWith(path, ".csv")) {
    std::ifstream f(path);
    if (!f) throw Error("feature file " + path + ": cannot open");
    t.layout = ParseHeader(path, f, expected);
    const int d = t.layout.Dimension();
    std::vector<std::vector<double>> rows;
    std::string line;
    int line_no = 2;
    while (std::getline(f, line)) {
      ++line_no;
      if (line.empty()) continue;
      std::vector<double> v;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) {
        char* end = nullptr;
        const double x = std::strtod(cell.c_str(), &end);
        if (cell.empty() || *end != '\0' || !std::isfinite(x))
          throw Error("feature file " + path + ":" + std::to_string(line_no) + ": column " +
                      std::to_string(v.size() + 1) + " is not a finite number ('" + cell + "')");
        v.push_back(x);
      }
      if (static_cast<int>(v.size()) != 3 + d)
        throw Error("feature file " + path + ":" + std::to_string(line_no) + ": " +
                    std::to_string(v.size()) + " columns, expected " + std::to_string(3 + d) +
                    " (item, category, configuration and " + std::to_string(d) + " values)");
      rows.push_back(std::move(v));
    }
    t.values.resize(static_cast<Eigen::Index>(rows.size()), d);
    for (size_t r = 0; r < rows.size(); ++r) {
      t.items.push_back(static_cast<int>(rows[r][0]));
      t.categories.push_back(static_cast<int>(rows[r][1]));
      t.configurations.push_back(static_cast<int>(rows[r][2]));
      for (int j = 0; j < d; ++j) t.values(static_cast<Eigen::Index>(r), j) = rows[r][3 + j];
    }
    return t;
  }
  if (!EndsWith(path, ".npy"))
    throw Error("feature file " + path + ": unknown extension (use .csv or .npy)");
  {
    std::ifstream h(path + ".header");
    if (!h) throw Error("feature file " + path + ": missing its layout file " + path + ".header");
    t.layout = ParseHeader(path + ".header", h, expected);
  }
  const int d = t.layout.Dimension();
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error("feature file " + path + ": cannot open");
  char magic[10];
  if (!f.read(magic, 10) || std::memcmp(magic, "\x93NUMPY\x01\x00", 8) != 0)
    throw Error("feature file " + path + ": not a NumPy 1.0 .npy file");
  const int len = static_cast<unsigned char>(magic[8]) | (static_cast<unsigned char>(magic[9]) << 8);
  std::string dict(len, '\0');
  if (!f.read(dict.data(), len)) throw Error("feature file " + path + ": short .npy header");
  if (dict.find("'descr': '<f8'") == std::string::npos ||
      dict.find("'fortran_order': False") == std::string::npos)
    throw Error("feature file " + path + ": expected a C-order float64 (<f8) array");
  const size_t sp = dict.find("'shape': (");
  long rows = -1, cols = -1;
  if (sp == std::string::npos ||
      std::sscanf(dict.c_str() + sp, "'shape': (%ld, %ld)", &rows, &cols) != 2 || rows < 0)
    throw Error("feature file " + path + ": expected a 2-d array shape in the .npy header");
  if (cols != 3 + d)
    throw Error("feature file " + path + ": " + std::to_string(cols) + " columns, but layout " +
                t.layout.ToString() + " needs " + std::to_string(3 + d));
  std::vector<double> buf(static_cast<size_t>(cols));
  t.values.resize(rows, d);
  for (long r = 0; r < rows; ++r) {
    if (!f.read(reinterpret_cast<char*>(buf.data()),
                static_cast<std::streamsize>(buf.size() * sizeof(double))))
      throw Error("feature file " + path + ": data end at row " + std::to_string(r) + " of " +
                  std::to_string(rows));
    for (double x : buf)
      if (!std::isfinite(x))
        throw Error("feature file " + path + ": row " + std::to_string(r) + " is not finite");
    t.items.push_back(static_cast<int>(buf[0]));
    t.categories.push_back(static_cast<int>(buf[1]));
    t.configurations.push_back(static_cast<int>(buf[2]));
    for (int j = 0; j < d; ++j) t.values(r, j) = buf[3 + j];
  }
  return t;
}

}  // namespace cb::perception::recognition
