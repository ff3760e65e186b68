//! SigmoidPair(): the MLP activation's sigmoid and its complement, both forms.
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// s = sigmoid(x) and r = sigmoid(-x) = 1 - s without cancellation, from one exponential:
// exp(-|x|) lies in (0, 1], so it cannot overflow, and both tails keep full relative precision.
inline void SigmoidPair(Scalar x, Scalar* s, Scalar* r) noexcept {
  const Scalar e = ExpOfNegative(std::fabs(x));
  const Scalar high = Scalar(1) / (Scalar(1) + e);  // sigmoid(|x|)
  const Scalar low = e * high;                      // sigmoid(-|x|)
  const bool positive = x >= Scalar(0);
  *s = positive ? high : low;
  *r = positive ? low : high;
}

