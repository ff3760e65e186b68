//! Series rule constant_divide for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// c / b as a series: Div() with a = (c, 0, 0, ...).
template <std::size_t N>
inline void ConstantDivide(Scalar c, const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  y[0] = c / b[0];
  for (std::size_t m = 1; m < N; ++m) {
    Scalar sum = -(y[0] * b[m]);
    for (std::size_t j = 1; j < m; ++j) sum -= y[j] * b[m - j];
    y[m] = sum / b[0];
  }
}
