#include "perception/recognition/classify/model_file.h"

#include <cstring>
#include <limits>
#include <sstream>

#include "cell/error.h"

namespace cb::perception::recognition {
namespace {

constexpr const char* kMagic = "clothbench-classifier 1";

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Splits "key rest" and checks the key.
std::string Expect(const std::string& line, const std::string& key, const std::string& path) {
  if (line.compare(0, key.size() + 1, key + " ") != 0) {
    throw Error(path + ": expected field '" + key + "', found '" + line.substr(0, 60) + "'");
  }
  return line.substr(key.size() + 1);
}

int ParseInt(const std::string& text, const std::string& what, const std::string& path) {
  std::istringstream s(text);
  long long v = 0;
  if (!(s >> v) || v < 0 || v > std::numeric_limits<int>::max()) {
    throw Error(path + ": field '" + what + "' should be a non-negative integer, is '" + text + "'");
  }
  return static_cast<int>(v);
}

}  // namespace

ModelWriter::ModelWriter(const std::string& path, const ModelHeader& header)
    : path_(path), out_(path, std::ios::binary) {
  if (!out_) throw Error(path + ": cannot open the model file for writing");
  out_ << kMagic << "\nclassifier " << header.classifier << "\ndimension " << header.dimension
       << "\nfeature_set " << header.feature_set << "\nclasses " << header.classes << "\n";
}

void ModelWriter::Scalar(const std::string& name, double value) {
  out_ << "scalar " << name << " " << Fmt(value) << "\n";
}

void ModelWriter::Matrix(const std::string& name, const Eigen::MatrixXd& m) {
  out_ << "matrix " << name << " " << m.rows() << " " << m.cols() << "\n";
  static_assert(sizeof(double) == 8, "float64 expected");
  out_.write(reinterpret_cast<const char*>(m.data()),
             static_cast<std::streamsize>(sizeof(double) * m.size()));
  out_ << "\n";
}

void ModelWriter::Text(const std::string& name, const std::string& bytes) {
  out_ << "text " << name << " " << bytes.size() << "\n";
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out_ << "\n";
}

void ModelWriter::Close() {
  out_ << "end\n";
  out_.close();
  if (!out_) throw Error(path_ + ": writing the model file failed");
}

ModelReader::ModelReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw Error(path + ": cannot open the model file");
  if (NextLine("magic") != kMagic) {
    throw Error(path + ": not a clothbench classifier model (expected '" + kMagic + "')");
  }
  header_.classifier = Expect(NextLine("classifier"), "classifier", path);
  header_.dimension = ParseInt(Expect(NextLine("dimension"), "dimension", path), "dimension", path);
  header_.feature_set = Expect(NextLine("feature_set"), "feature_set", path);
  header_.classes = ParseInt(Expect(NextLine("classes"), "classes", path), "classes", path);
}

std::string ModelReader::NextLine(const std::string& what) {
  std::string line;
  if (!std::getline(in_, line)) throw Error(path_ + ": truncated model file, missing " + what);
  return line;
}

double ModelReader::Scalar(const std::string& name) {
  const std::string rest = Expect(NextLine(name), "scalar " + name, path_);
  std::istringstream s(rest);
  double v = 0;
  if (!(s >> v)) throw Error(path_ + ": field '" + name + "' is not a number: '" + rest + "'");
  return v;
}

Eigen::MatrixXd ModelReader::Matrix(const std::string& name) {
  const std::string rest = Expect(NextLine(name), "matrix " + name, path_);
  std::istringstream s(rest);
  long long rows = -1, cols = -1;
  if (!(s >> rows >> cols) || rows < 0 || cols < 0 || rows * cols > (1LL << 31)) {
    throw Error(path_ + ": matrix '" + name + "' has a bad shape '" + rest + "'");
  }
  Eigen::MatrixXd m(rows, cols);
  in_.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(sizeof(double) * m.size()));
  if (!in_) throw Error(path_ + ": matrix '" + name + "' is truncated");
  NextLine(name);
  return m;
}

std::string ModelReader::Text(const std::string& name) {
  const std::string rest = Expect(NextLine(name), "text " + name, path_);
  const int n = ParseInt(rest, name, path_);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  in_.read(bytes.data(), n);
  if (!in_) throw Error(path_ + ": text field '" + name + "' is truncated");
  NextLine(name);
  return bytes;
}

void ModelReader::ExpectEnd() {
  if (NextLine("end") != "end") throw Error(path_ + ": expected 'end' after the last field");
}

ModelHeader ReadModelHeader(const std::string& path) { return ModelReader(path).header(); }

}  // namespace cb::perception::recognition
