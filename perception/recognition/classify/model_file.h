#pragma once
// The classifier model file (docs/recognition.md, "Model file"): a text header naming the
// classifier, the feature dimension, the feature-set tag and the class count, then named
// fields, each a text line followed (for matrices and blobs) by raw little-endian bytes, so a
// saved model reloads bit for bit.
//
//   clothbench-classifier 1
//   classifier <name>
//   dimension <D>
//   feature_set <tag>
//   classes <C>
//   scalar <name> <value printed with 17 significant digits>
//   matrix <name> <rows> <cols>\n<rows*cols float64, column-major>
//   text <name> <bytes>\n<bytes>
//   end

#include <cstdint>
#include <fstream>
#include <string>

#include <Eigen/Dense>

namespace cb::perception::recognition {

struct ModelHeader {
  std::string classifier;
  int dimension = 0;
  std::string feature_set;
  int classes = 0;
};

/// Writes a model file; throws cb::Error if the file cannot be written.
class ModelWriter {
 public:
  ModelWriter(const std::string& path, const ModelHeader& header);
  void Scalar(const std::string& name, double value);
  void Matrix(const std::string& name, const Eigen::MatrixXd& m);
  void Text(const std::string& name, const std::string& bytes);
  /// Writes the end marker and checks the stream; call once after the last field.
  void Close();

 private:
  std::string path_;
  std::ofstream out_;
};

/// Reads a model file field by field, in the order written; every mismatch (missing file, wrong
/// magic, other field name, truncated data) throws cb::Error naming the file and the field.
class ModelReader {
 public:
  explicit ModelReader(const std::string& path);
  const ModelHeader& header() const { return header_; }
  const std::string& path() const { return path_; }
  double Scalar(const std::string& name);
  Eigen::MatrixXd Matrix(const std::string& name);
  std::string Text(const std::string& name);
  void ExpectEnd();

 private:
  std::string NextLine(const std::string& what);
  std::string path_;
  std::ifstream in_;
  ModelHeader header_;
};

/// Reads only the header (for LoadClassifier's dispatch and checks).
ModelHeader ReadModelHeader(const std::string& path);

}  // namespace cb::perception::recognition
