// Hion trainer — reverse-mode differentiation of the generator MLP's Taylor-mode forward pass.
//
// Mlp::Forward(params, x, tape) reports each step to an MlpTape; Backward() then replays the
// tape in reverse and turns cotangents of the output coefficients into derivatives with respect
// to the weights (and, when asked, to the input coefficients). Several cotangents ("seeds", one
// per residual) are propagated at once as the column blocks of one matrix, so a linear layer is
// one matrix product for all of them.
//
// Nothing is derived by hand but the chain rule: the (K+1) x (K+1) Jacobian of SiLU on a Taylor
// series comes from evaluating the runtime's own Taylor SiLU on ceres::Jet coefficients.
#ifndef HION_TRAIN_MLP_REVERSE_H_
#define HION_TRAIN_MLP_REVERSE_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <ceres/jet.h>

#include "hion/taylor.h"

namespace hion::train {

/// Records one Mlp::Forward<K> evaluation on doubles. Reusable: Clear() keeps the storage.
template <int K>
class MlpTape {
 public:
  static constexpr int kCoefficients = K + 1;
  using Matrix = Eigen::MatrixXd;

  void Clear() {
    ops_.clear();
    num_inputs_ = num_jacobians_ = 0;
  }

  // --- the hooks Mlp::Forward calls -----------------------------------------------------------
  template <class M>
  void Linear(std::ptrdiff_t param_offset, const M& input) {
    if (num_inputs_ == inputs_.size()) inputs_.emplace_back();
    inputs_[num_inputs_] = input;
    ops_.push_back({Op::kLinear, param_offset, num_inputs_++});
  }
  template <class M>
  void Silu(const M& pre_activation) {
    using J = ceres::Jet<double, kCoefficients>;
    if (num_jacobians_ == jacobians_.size()) jacobians_.emplace_back();
    std::vector<double>& jac = jacobians_[num_jacobians_];
    const int rows = static_cast<int>(pre_activation.rows());
    jac.resize(static_cast<std::size_t>(rows) * kCoefficients * kCoefficients);
    for (int r = 0; r < rows; ++r) {
      Taylor<J, K> a;
      for (int m = 0; m <= K; ++m) a.c[m] = J(pre_activation(r, m), m);
      const Taylor<J, K> y = silu(a);
      // jac[r][j][m] = d y_j / d a_m
      for (int j = 0; j <= K; ++j)
        for (int m = 0; m <= K; ++m)
          jac[(static_cast<std::size_t>(r) * kCoefficients + j) * kCoefficients + m] = y.c[j].v[m];
    }
    ops_.push_back({Op::kSilu, 0, num_jacobians_++});
  }
  void Branch() { ops_.push_back({Op::kBranch, 0, 0}); }
  void Join() { ops_.push_back({Op::kJoin, 0, 0}); }

  /// Reverse pass.
  ///
  /// `cotangent` holds S seeds side by side: column s*(K+1)+m is d r_s / d y(:, m) for the
  /// network output y. Adds d r_s / d params to row s of the row-major `jacobian` (row stride
  /// `stride`; the network's first parameter at column 0). Returns the cotangents of the input
  /// in the same layout when `want_input`, else an empty matrix.
  Matrix Backward(const double* params, Matrix cotangent, int seeds, double* jacobian,
                  int stride, bool want_input) const {
    std::vector<Matrix> skips;
    for (std::size_t k = ops_.size(); k-- > 0;) {
      const Op& op = ops_[k];
      switch (op.kind) {
        case Op::kLinear: {
          const Matrix& x = inputs_[op.index];
          const Eigen::Index rows = cotangent.rows(), cols = x.rows();
          Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
              w(params + op.param_offset, rows, cols);
          for (int s = 0; s < seeds; ++s) {
            double* row = jacobian + static_cast<std::ptrdiff_t>(s) * stride + op.param_offset;
            Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
                dw(row, rows, cols);
            const auto block = cotangent.middleCols(s * kCoefficients, kCoefficients);
            dw.noalias() += block * x.transpose();
            Eigen::Map<Eigen::VectorXd>(row + rows * cols, rows) += block.col(0);
          }
          if (k == 0 && !want_input) return Matrix();
          cotangent = w.transpose() * cotangent;
          break;
        }
        case Op::kSilu: {
          const std::vector<double>& jac = jacobians_[op.index];
          for (Eigen::Index r = 0; r < cotangent.rows(); ++r) {
            const double* jr = jac.data() + r * kCoefficients * kCoefficients;
            for (int s = 0; s < seeds; ++s) {
              double in[kCoefficients], out[kCoefficients] = {};
              for (int j = 0; j <= K; ++j) in[j] = cotangent(r, s * kCoefficients + j);
              for (int j = 0; j <= K; ++j)
                for (int m = 0; m <= j; ++m) out[m] += in[j] * jr[j * kCoefficients + m];
              for (int m = 0; m <= K; ++m) cotangent(r, s * kCoefficients + m) = out[m];
            }
          }
          break;
        }
        case Op::kJoin:  // h = h + block(h): the skip path gets the same cotangent
          skips.push_back(cotangent);
          break;
        case Op::kBranch:
          cotangent += skips.back();
          skips.pop_back();
          break;
      }
    }
    return cotangent;
  }

 private:
  struct Op {
    enum Kind { kLinear, kSilu, kBranch, kJoin } kind;
    std::ptrdiff_t param_offset;
    std::size_t index;  // into inputs_ (Linear) or jacobians_ (Silu)
  };
  std::vector<Op> ops_;
  std::vector<Matrix> inputs_;
  std::vector<std::vector<double>> jacobians_;
  std::size_t num_inputs_ = 0, num_jacobians_ = 0;
};

}  // namespace hion::train

#endif  // HION_TRAIN_MLP_REVERSE_H_
