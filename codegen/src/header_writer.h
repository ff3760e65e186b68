// HeaderWriter: writes one controller header (generator.h) for one target form. Internal to
// codegen/src. Its sections are defined in several files:
//   header_writer.cpp    the order of the sections, file comment, sizes, metadata, Output, Model;
//   network_emitter.cpp  the generator networks: weights, layer helpers and forward pass, per form;
//   system_emitter.cpp   the control definition F_u (recorded graph) and its series rules;
//   evaluate_emitter.cpp Evaluate(): invariant mask, Taylor operator, co-state inputs.
// The form decides only how the layers are laid out and looped over; every form computes the
// same operations in the same order.
#ifndef HION_CODEGEN_SRC_HEADER_WRITER_H_
#define HION_CODEGEN_SRC_HEADER_WRITER_H_

#include <string>
#include <vector>

#include "hion/codegen/generator.h"
#include "hion/model/spec.h"

namespace hion::codegen::detail {

/// One generator network's layer, sliced from its flat parameter array (mlp.h layout).
struct Layer {
  int out = 0, in = 0;
  std::vector<double> weight;  ///< out x in, row-major
  std::vector<double> bias;
};

/// The layers of a network with `in` inputs and `out` outputs, in parameter order.
std::vector<Layer> SliceLayers(const model::NetworkSpec& net, int in, int out,
                               const std::vector<double>& params);

/// Number of parameters of such a network.
long long ParamCount(const model::NetworkSpec& net, int in, int out);

/// m! as a double (exact for the degrees allowed).
inline double Factorial(int m) {
  double f = 1.0;
  for (int j = 2; j <= m; ++j) f *= j;
  return f;
}

/// C(n, m), as hion::TimePower builds it: exact small integers.
inline double Binomial(int n, int m) {
  double b = 1.0;
  for (int j = 0; j < m; ++j) b = b * (n - j) / (j + 1);
  return b;
}

/// (m + 1)(m + 2)...(m + d): the factor of DerivativeSeries.
inline double Rising(int m, int d) {
  double f = 1.0;
  for (int j = 1; j <= d; ++j) f *= m + j;
  return f;
}

class HeaderWriter {
 public:
  /// `weights`, `system` and `options` are validated (GenerateHeader()) and outlive the writer;
  /// options.degree is resolved (not -1).
  HeaderWriter(const model::WeightsFile& weights, const SystemModel& system,
               const Options& options);

  /// The whole header; false (with `error`) if F_u cannot be written in the scalar type.
  bool Write(std::string* header, std::string* error);

 private:
  bool CortexM() const { return opt_.target == TargetForm::kCortexM; }
  std::string Lit(double v) const;
  std::string ScalarName() const;
  std::string Guard() const;

  // header_writer.cpp
  std::string NetworkSummary(const model::NetworkSpec& net, int in, int out) const;
  void Preamble();
  std::string FormComment() const;
  void Sizes();
  std::string DoubleLiteral(double v) const;
  std::string DoubleArray(const std::vector<double>& v) const;
  void Metadata();
  void TrainingBoxSection();
  void OutputStruct();
  void Tables();
  void ModelStruct();

  // network_emitter.cpp
  void MlpHelpers();
  void SiluHelper(int n, bool linear_argument);
  void LinearHelper(int coefficients);
  void HostLinearHelper(int rows);
  void WeightArray(const std::string& name, const std::string& shape,
                   const std::vector<double>& values);
  int Padded(int rows) const;
  void HostLayerArrays(const std::string& weight_name, const std::string& bias_name,
                       const Layer& layer);
  void Network(const std::string& prefix, const std::string& title, const model::NetworkSpec& net,
               int in, int out, const std::vector<double>& params, int coefficients,
               bool time_input);
  void CortexMNetwork(const std::string& prefix, const model::NetworkSpec& net, int coefficients,
                      bool time_input);
  void HostNetwork(const std::string& prefix, const model::NetworkSpec& net, int in, int out,
                   const std::vector<Layer>& layers, const std::vector<std::string>& bias,
                   int coefficients, bool time_input);

  // system_emitter.cpp
  bool CheckControlGraph(std::string* error);
  void FuHelpers();
  bool HasPair(int i) const;
  void ControlDefinition();

  // evaluate_emitter.cpp
  std::string Times(double factor, const std::string& expr) const;
  std::string ShiftName(int i) const;
  void EvaluateFunction();
  void MaskedInputs();
  void TaylorOperator();
  void CostateStage();

  const model::WeightsFile& w_;
  const SystemModel& sys_;
  const Options& opt_;
  int p_ = 0, k_ = 0, n_ = 0, m_ = 0, r_ = 0;
  int degree_ = 0, control_degree_ = 0, nc_ = 0, nu_ = 0;
  int state_in_ = 0, costate_in_ = 0;
  std::vector<bool> invariant_;
  std::vector<bool> needed_;
  std::string qualified_;
  std::string out_;
};

}  // namespace hion::codegen::detail

#endif  // HION_CODEGEN_SRC_HEADER_WRITER_H_
