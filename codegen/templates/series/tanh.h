//! Series rule tanh for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// tanh: y' = (1 - y^2) a', with 1 - y_0^2 = 4 s(2 a_0) s(-2 a_0) (no cancellation).
template <std::size_t N>
inline void Tanh(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  y[0] = std::tanh(a[0]);
  if constexpr (N > 1) {
    Scalar w[N - 1];
    Scalar sp, sn;
    SigmoidPair(Scalar(2) * a[0], &sp, &sn);
    w[0] = Scalar(4) * sp * sn;
    for (std::size_t m = 1; m < N; ++m) {
      Scalar sum = a[1] * w[m - 1];
      for (std::size_t j = 2; j <= m; ++j) sum += static_cast<Scalar>(j) * a[j] * w[m - j];
      y[m] = sum * kInverse[m];
      if (m + 1 < N) {
        Scalar ws = Scalar(-2) * y[0] * y[m];
        for (std::size_t j = 1; j < m; ++j) ws -= y[j] * y[m - j];
        w[m] = ws;
      }
    }
  }
}
