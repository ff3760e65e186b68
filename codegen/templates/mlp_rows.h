//! SiluRows() and AddTo(), both forms; after the Silu() overloads, which SiluRows() calls.
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
template <std::size_t Rows, std::size_t N>
inline void SiluRows(Scalar (&x)[Rows][N]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r) Silu(x[r]);
}

// h += f (the skip connection around a residual block), element by element: for either layout.
template <std::size_t Rows, std::size_t N>
inline void AddTo(Scalar (&h)[Rows][N], const Scalar (&f)[Rows][N]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r)
    for (std::size_t m = 0; m < N; ++m) h[r][m] += f[r][m];
}

