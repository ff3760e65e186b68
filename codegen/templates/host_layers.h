//! The host form's entry layer, activations and transposes, coefficient-major (LinearColumns()
//! is written per size).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// The state generator's entry layer (see LinearTimeInput()), coefficient-major: y[0] = W x + b,
// y[1] = W's first column (the weights of t_hat), y[m] = 0 for m >= 2. wt is W transposed and
// b the bias, both padded with zeros to Out rows (see LinearColumns()).
template <std::size_t N, std::size_t Out, std::size_t In>
inline void LinearTimeInputColumns(const Scalar (&wt)[In * Out], const Scalar (&b)[Out],
                                   const Scalar (&x)[In], Scalar (&y)[N][Out]) noexcept {
  Scalar acc[Out];
  for (std::size_t r = 0; r < Out; ++r) acc[r] = wt[r] * x[0];
  for (std::size_t c = 1; c < In; ++c)
    for (std::size_t r = 0; r < Out; ++r) acc[r] += wt[c * Out + r] * x[c];
  for (std::size_t r = 0; r < Out; ++r) y[0][r] = acc[r] + b[r];
  if constexpr (N > 1)
    for (std::size_t r = 0; r < Out; ++r) y[1][r] = wt[r];
  for (std::size_t m = 2; m < N; ++m)
    for (std::size_t r = 0; r < Out; ++r) y[m][r] = Scalar(0);
}

// In place: Silu() (or SiluLinearArgument()) of every row of a coefficient-major layer, the
// rows side by side.
template <std::size_t N, std::size_t Rows>
inline void SiluColumns(Scalar (&x)[N][Rows]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r) {
    Scalar a[N];
    for (std::size_t m = 0; m < N; ++m) a[m] = x[m][r];
    Silu(a);
    for (std::size_t m = 0; m < N; ++m) x[m][r] = a[m];
  }
}
template <std::size_t N, std::size_t Rows>
inline void SiluLinearArgumentColumns(Scalar (&x)[N][Rows]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r) {
    Scalar a[N];
    for (std::size_t m = 0; m < N; ++m) a[m] = x[m][r];
    SiluLinearArgument(a);
    for (std::size_t m = 0; m < N; ++m) x[m][r] = a[m];
  }
}

// y[j][i] = x[i][j] for j < C: between the networks' row-major series and the host form's
// coefficient-major (and padded) layout.
template <std::size_t A, std::size_t B, std::size_t C>
inline void Transpose(const Scalar (&x)[A][B], Scalar (&y)[C][A]) noexcept {
  static_assert(C <= B, "y has more rows than x has columns");
  for (std::size_t i = 0; i < A; ++i)
    for (std::size_t j = 0; j < C; ++j) y[j][i] = x[i][j];
}

