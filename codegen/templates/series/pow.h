//! Series rule pow for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// a^n, n >= 0, by repeated squaring (as hion::pow(Taylor, int)).
template <std::size_t N>
inline void Pow(const Scalar (&a)[N], int n, Scalar (&y)[N]) noexcept {
  Scalar base[N], t[N];
  for (std::size_t m = 0; m < N; ++m) {
    base[m] = a[m];
    y[m] = Scalar(0);
  }
  y[0] = Scalar(1);
  while (n > 0) {
    if (n & 1) {
      Mul(y, base, t);
      for (std::size_t m = 0; m < N; ++m) y[m] = t[m];
    }
    n >>= 1;
    if (n > 0) {
      Mul(base, base, t);
      for (std::size_t m = 0; m < N; ++m) base[m] = t[m];
    }
  }
}
