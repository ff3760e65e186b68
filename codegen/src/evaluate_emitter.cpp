// HeaderWriter's Evaluate() (header_writer.h): the invariant mask, the state generator call,
// the Taylor operator, F_u (system_emitter.cpp) and the co-state generator on their outputs.
#include <algorithm>

#include "header_writer.h"
#include "text.h"

namespace hion::codegen::detail {
using text::Str;
using text::SumStatement;

// "factor * expr", dropping an exact factor of 1.
std::string HeaderWriter::Times(double factor, const std::string& expr) const {
  return factor == 1.0 ? expr : Lit(factor) + " * " + expr;
}

std::string HeaderWriter::ShiftName(int i) const { return "shift" + Str(i); }

// Evaluate(): stages 0 to 4 in order.
void HeaderWriter::EvaluateFunction() {
  std::string& o = out_;
  o += "/// Evaluates the model at elapsed time t_hat (s since the observation x_o) towards the\n"
       "/// reference x_r; see the file comment. No heap, no exceptions; NaN in, NaN out.\n";
  o += "inline void Evaluate(Scalar t_hat, const Scalar x_o[kStates], const Scalar x_r[kReferenced],\n"
       "                     Output* out) noexcept {\n";

  MaskedInputs();
  // Stage 1.
  o += "\n  // Stage 1: state generator N(t_hat + e), " + Str(p_) + " series of degree " +
       Str(degree_) + ".\n";
  o += "  Scalar generated[" + Str(p_) + "][" + Str(nc_) + "];\n";
  o += "  detail::StateGenerator(input, generated);\n";

  TaylorOperator();
  // Stage 3.
  ControlDefinition();
  for (int d = 0; d <= control_degree_; ++d)
    for (int c = 0; c < m_; ++c)
      o += "  out->control[" + Str(d) + "][" + Str(c) + "] = " +
           Times(Factorial(d), "u[" + Str(c) + "][" + Str(d) + "]") + ";\n";

  if (opt_.costate) CostateStage();
  o += "}\n\n";
}

// Stage 0: the invariant mask and the state generator's inputs.
void HeaderWriter::MaskedInputs() {
  const model::ProblemSpec& problem = w_.problem;
  std::string& o = out_;
  bool any_invariant = false;
  for (int i = 0; i < p_; ++i) any_invariant |= invariant_[static_cast<std::size_t>(i)];
  o += "  // Stage 0: invariant mask. ";
  if (any_invariant) {
    o += "Invariant primitives are shifted to 0 (x - x is exactly 0, so\n"
         "  // shifting back is exact too).\n";
    for (int i = 0; i < p_; ++i)
      if (invariant_[static_cast<std::size_t>(i)])
        o += "  const Scalar " + ShiftName(i) + " = x_o[" + Str(i) + "];\n";
  } else {
    o += "(No primitive is invariant: the inputs pass unchanged.)\n";
  }
  const auto observed = [&](int s) {
    const std::string x = "x_o[" + Str(s) + "]";
    return s < p_ && invariant_[static_cast<std::size_t>(s)] ? x + " - " + ShiftName(s) : x;
  };
  const auto reference = [&](int j) {
    const int target = problem.cost.referenced[static_cast<std::size_t>(j)];
    const std::string x = "x_r[" + Str(j) + "]";
    return target < p_ && invariant_[static_cast<std::size_t>(target)] ? x + " - " + ShiftName(target)
                                                                        : x;
  };
  o += "  // Masked inputs (t_hat, x_o, x_r) of the state generator.\n";
  o += "  Scalar input[" + Str(state_in_) + "];\n";
  o += "  input[0] = t_hat;\n";
  for (int s = 0; s < n_; ++s) o += "  input[" + Str(1 + s) + "] = " + observed(s) + ";\n";
  for (int j = 0; j < r_; ++j) o += "  input[" + Str(1 + n_ + j) + "] = " + reference(j) + ";\n";

}

// Stage 2: the Taylor operator q, then x_h and its derivatives.
void HeaderWriter::TaylorOperator() {
  std::string& o = out_;
  bool any_invariant = false;
  for (int i = 0; i < p_; ++i) any_invariant |= invariant_[static_cast<std::size_t>(i)];
  o += "\n  // Stage 2: Taylor operator, in the masked frame:\n"
       "  //   q_i = sum_{n<k} x_o[n p + i] (t_hat + e)^n / n! + N_i (t_hat + e)^k,\n"
       "  //   (t_hat + e)^n = sum_s C(n, s) t_hat^(n-s) e^s.\n";
  o += "  const Scalar t1 = t_hat;\n";
  for (int j = 2; j <= k_; ++j)
    o += "  const Scalar t" + Str(j) + " = t" + Str(j - 1) + " * t_hat;\n";
  const auto tpow = [&](int j) { return j == 0 ? Lit(1.0) : "t" + Str(j); };
  // Coefficients of (t_hat + e)^k, as TimePower builds them: C(k, s) * t_hat^(k - s).
  const int top = std::min(k_, degree_);
  o += "  const Scalar tk[" + Str(top + 1) + "] = {";
  for (int s = 0; s <= top; ++s)
    o += std::string(s ? ", " : "") + Times(Binomial(k_, s), tpow(k_ - s));
  o += "};  // (t_hat + e)^" + Str(k_) + "\n";
  o += "  Scalar q[" + Str(p_) + "][" + Str(nc_) + "];\n";
  for (int i = 0; i < p_; ++i) {
    for (int m = 0; m <= degree_; ++m) {
      std::vector<std::string> terms;
      for (int j = std::max(0, m - k_); j <= m; ++j)
        terms.push_back("generated[" + Str(i) + "][" + Str(j) + "] * tk[" + Str(m - j) + "]");
      for (int n = 0; n < k_; ++n) {
        if (m > n) continue;
        // (C(n, m) t_hat^(n - m)) * (x_o^(n) / n!)
        const double inv_fact = 1.0 / Factorial(n);
        const std::string obs = "input[" + Str(1 + n * p_ + i) + "]";
        const std::string power = Times(Binomial(n, m), tpow(n - m));
        const std::string scaled = Times(inv_fact, obs);
        if (power == Lit(1.0)) terms.push_back(scaled);
        else terms.push_back(power + " * " + (inv_fact == 1.0 ? obs : "(" + scaled + ")"));
      }
      o += SumStatement("  q[" + Str(i) + "][" + Str(m) + "] = ", terms);
    }
  }
  // The predicted primitives (shifted back) and their derivatives.
  if (any_invariant) {
    o += "  // Shifted back: the predicted primitives' series x_h.\n";
    o += "  Scalar qh[" + Str(p_) + "][" + Str(nc_) + "];\n";
    for (int i = 0; i < p_; ++i) {
      const bool inv = invariant_[static_cast<std::size_t>(i)];
      for (int m = 0; m <= degree_; ++m)
        o += "  qh[" + Str(i) + "][" + Str(m) + "] = q[" + Str(i) + "][" + Str(m) + "]" +
             (inv && m == 0 ? " + " + ShiftName(i) : "") + ";\n";
    }
  } else {
    o += "  const Scalar (&qh)[" + Str(p_) + "][" + Str(nc_) +
         "] = q;  // nothing was shifted: x_h's series are q's\n";
  }
  o += "  // d-th derivative = d! c_d.\n";
  for (int d = 0; d <= degree_; ++d)
    for (int i = 0; i < p_; ++i)
      o += "  out->state_derivative[" + Str(d) + "][" + Str(i) + "] = " +
           Times(Factorial(d), "qh[" + Str(i) + "][" + Str(d) + "]") + ";\n";
  for (int d = 0; d < k_; ++d)
    for (int i = 0; i < p_; ++i)
      o += "  out->state[" + Str(d * p_ + i) + "] = out->state_derivative[" + Str(d) + "][" +
           Str(i) + "];\n";

}

// Stage 4: the co-state generator on (t_hat, x_o, x_r, q, ..., q^(k), u).
void HeaderWriter::CostateStage() {
  std::string& o = out_;
  o += "\n  // Stage 4: co-state generator on (t_hat, x_o, x_r, q, q', ..., q^(k), u) in the\n"
       "  // masked frame, series of degree " + Str(control_degree_) + ".\n";
  o += "  Scalar costate_input[" + Str(costate_in_) + "][" + Str(nu_) + "] = {};\n";
  o += "  costate_input[0][0] = t_hat;\n";
  if (nu_ > 1) o += "  costate_input[0][1] = " + Lit(1.0) + ";\n";
  for (int s = 0; s < n_ + r_; ++s)
    o += "  costate_input[" + Str(1 + s) + "][0] = input[" + Str(1 + s) + "];\n";
  int row = 1 + n_ + r_;
  for (int d = 0; d <= k_; ++d)
    for (int i = 0; i < p_; ++i, ++row)
      for (int m = 0; m <= control_degree_; ++m)
        o += "  costate_input[" + Str(row) + "][" + Str(m) + "] = " +
             Times(Rising(m, d), "q[" + Str(i) + "][" + Str(m + d) + "]") + ";\n";
  for (int c = 0; c < m_; ++c, ++row)
    for (int m = 0; m <= control_degree_; ++m)
      o += "  costate_input[" + Str(row) + "][" + Str(m) + "] = u[" + Str(c) + "][" + Str(m) +
           "];\n";
  o += "  Scalar lambda[" + Str(n_) + "][" + Str(nu_) + "];\n";
  o += "  detail::CostateGenerator(costate_input, lambda);\n";
  for (int d = 0; d <= control_degree_; ++d)
    for (int s = 0; s < n_; ++s)
      o += "  out->costate[" + Str(d) + "][" + Str(s) + "] = " +
           Times(Factorial(d), "lambda[" + Str(s) + "][" + Str(d) + "]") + ";\n";
}

}  // namespace hion::codegen::detail
