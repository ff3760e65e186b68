//! Series rule sin for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
template <std::size_t N>
inline void Sin(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  if constexpr (N == 1) {
    y[0] = std::sin(a[0]);
  } else {
    Scalar c[N];
    SinCos(a, y, c);
  }
}
