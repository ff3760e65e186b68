//! The cortex-m form's entry layer of the state generator (Linear() is written per size).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// The state generator's entry layer, W (t_hat, x_o, x_r) + b: as series, t_hat + e has the
// coefficients (t_hat, 1, 0, ...) and the other inputs are constants, so row r's series is
// (W[r] x + b[r], W[r][0], 0, ...), N coefficients. Each finished row goes to store(r, series)
// (see Linear()).
template <std::size_t N, std::size_t Out, std::size_t In, class Store>
inline void LinearTimeInput(const Scalar (&w)[Out * In], const Scalar (&b)[Out],
                            const Scalar (&x)[In], Store&& store) noexcept {
  for (std::size_t r = 0; r < Out; ++r) {
    const Scalar* row = w + r * In;
    Scalar acc = row[0] * x[0];
    for (std::size_t c = 1; c < In; ++c) acc += row[c] * x[c];
    Scalar y[N] = {};
    y[0] = acc + b[r];
    if constexpr (N > 1) y[1] = row[0];
    store(r, y);
  }
}

