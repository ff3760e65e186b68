// HeaderWriter's generator networks (header_writer.h): the weights, the layer helpers and the
// forward pass, in the header's form (TargetForm). Every form computes each row's sums and
// recurrences with the same operations in the same order.
#include <algorithm>
#include <set>

#include "header_writer.h"
#include "templates.h"
#include "text.h"

namespace hion::codegen::detail {

using text::Statements;
using text::Str;
using text::SumLine;
using text::SumStatement;
using text::Suffix;
using text::ToScalar;
using text::Wrap;

std::vector<Layer> SliceLayers(const model::NetworkSpec& net, int in, int out,
                               const std::vector<double>& params) {
  std::vector<std::pair<int, int>> shapes;
  const int w = net.width, e = net.width / 2;
  shapes.emplace_back(w, in);
  for (int i = 0; i < net.blocks * net.depth; ++i) shapes.emplace_back(w, w);
  shapes.emplace_back(e, w);
  shapes.emplace_back(out, e);
  std::vector<Layer> layers;
  std::size_t p = 0;
  for (const auto& [rows, cols] : shapes) {
    Layer layer;
    layer.out = rows;
    layer.in = cols;
    const auto n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
    layer.weight.assign(params.begin() + static_cast<std::ptrdiff_t>(p),
                        params.begin() + static_cast<std::ptrdiff_t>(p + n));
    p += n;
    layer.bias.assign(params.begin() + static_cast<std::ptrdiff_t>(p),
                      params.begin() + static_cast<std::ptrdiff_t>(p + static_cast<std::size_t>(rows)));
    p += static_cast<std::size_t>(rows);
    layers.push_back(std::move(layer));
  }
  return layers;
}

long long ParamCount(const model::NetworkSpec& net, int in, int out) {
  const long long w = net.width, e = net.width / 2;
  return (in * w + w) + static_cast<long long>(net.blocks) * net.depth * (w * w + w) +
         (w * e + e) + (e * out + out);
}

namespace {

// Output rows computed together by Linear() on series of `coefficients` coefficients: one
// accumulator per row and coefficient, so that each weight and each input is loaded once per
// block and the sums run side by side; at most 16 accumulators, which leaves a Cortex-M4F's
// 32 single-precision registers room for the operands.
int LinearBlock(int coefficients) { return std::max(1, std::min(5, 16 / coefficients)); }

}  // namespace

// The activation and layer helpers of the header's form, before F_u's series rules.
void HeaderWriter::MlpHelpers() {
  out_ += opt_.scalar == ScalarType::kDouble ? templates::exp_of_negative_double
          : CortexM()                        ? templates::exp_of_negative_float_cortex_m
                                             : templates::exp_of_negative_float_host;
  if (opt_.scalar == ScalarType::kFloat) out_ += templates::exp_of_negative_generic;
  out_ += templates::sigmoid_pair;
  SiluHelper(nc_, /*linear_argument=*/false);
  if (opt_.costate && nu_ != nc_) SiluHelper(nu_, /*linear_argument=*/false);
  SiluHelper(nc_, /*linear_argument=*/true);
  out_ += templates::mlp_rows;
  if (CortexM()) {
    out_ += templates::cortex_m_layers;
    LinearHelper(nc_);
    if (opt_.costate && nu_ != nc_) LinearHelper(nu_);
  } else {
    out_ += templates::host_layers;
    std::set<int> rows;  // the layer sizes, padded
    for (const int r : {w_.state_network.width, w_.state_network.width / 2, p_})
      rows.insert(Padded(r));
    if (opt_.costate)
      for (const int r : {w_.costate_network.width, w_.costate_network.width / 2, n_})
        rows.insert(Padded(r));
    for (const int r : rows) HostLinearHelper(r);
  }
  out_ += "\n";
}

// Silu() (linear_argument: SiluLinearArgument()) for series of n coefficients, written out:
// the operations of the recurrence's loops in their order, with the indices fixed, so that
// no optimisation level keeps a loop (at -O2 and -Os GCC keeps the loops of a template).
void HeaderWriter::SiluHelper(int n, bool linear_argument) {
  const std::string nn = Str(n);
  const auto at = [](const char* array, int i) { return std::string(array) + "[" + Str(i) + "]"; };
  std::string& o = out_;
  if (linear_argument) {
    o += "// Silu() for an argument that is linear in the time offset (a_m = 0 for m >= 2), as in the\n"
         "// state generator's entry layer: the recurrences lose their inner sums.\n";
  } else {
    o += "// In place: a <- SiLU(a) = a sigmoid(a) for a series of " + nn + " normalised Taylor coefficient(s).\n"
         "// s' = w a' with w = s (1 - s) gives m s_m = sum_{j=1..m} j a_j w_{m-j}; w_0 = s(a_0) s(-a_0)\n"
         "// (not s_0 - s_0^2, which cancels to 0 for |a_0| >> 1), w_m = (1 - 2 s_0) s_m - sum s_j s_{m-j}.\n";
  }
  o += std::string("inline void ") + (linear_argument ? "SiluLinearArgument" : "Silu") +
       "(Scalar (&a)[" + nn + "]) noexcept {\n";
  o += "  Scalar s[" + nn + "];\n  Scalar r0;\n  SigmoidPair(a[0], &s[0], &r0);\n";
  if (n > 1) {
    o += "  Scalar w[" + Str(n - 1) + "];\n";
    o += "  w[0] = s[0] * r0;\n";
    if (n > 2) o += "  const Scalar d0 = r0 - s[0];  // 1 - 2 s_0, as accurate as s_0\n";
    for (int m = 1; m < n; ++m) {
      if (linear_argument) {
        o += "  " + at("s", m) + " = a[1] * " + at("w", m - 1) + " * " + at("kInverse", m) + ";\n";
      } else {
        std::vector<std::string> sum{"a[1] * " + at("w", m - 1)};
        for (int j = 2; j <= m; ++j)
          sum.push_back("+ " + Lit(j) + " * " + at("a", j) + " * " + at("w", m - j));
        sum.back() += ") * " + at("kInverse", m) + ";";
        o += SumLine("  " + at("s", m) + " = (", sum, " ", "");
      }
      if (m + 1 < n) {
        std::vector<std::string> ws{"d0 * " + at("s", m)};
        for (int j = 1; j < m; ++j) ws.push_back("- " + at("s", j) + " * " + at("s", m - j));
        ws.back() += ";";
        o += SumLine("  " + at("w", m) + " = ", ws, " ", "");
      }
    }
  }
  if (linear_argument) {
    for (int m = n - 1; m >= 1; --m)
      o += "  " + at("a", m) + " = a[0] * " + at("s", m) + " + a[1] * " + at("s", m - 1) + ";\n";
    o += "  a[0] = a[0] * s[0];\n";
  } else {
    o += "  // a <- a * s (Cauchy product), top coefficient first\n";
    for (int m = n - 1; m >= 0; --m) {
      std::vector<std::string> terms{"a[0] * " + at("s", m)};
      for (int j = 1; j <= m; ++j) terms.push_back(at("a", j) + " * " + at("s", m - j));
      o += SumStatement("  " + at("a", m) + " = ", terms);
    }
  }
  o += "}\n\n";
}

// y = W x + b on series of `coefficients` coefficients, rows handed to a store callback.
void HeaderWriter::LinearHelper(int coefficients) {
  const std::string nn = Str(coefficients);
  const int block = LinearBlock(coefficients);
  const std::string bs = Str(block);
  const auto acc = [](int row, int m) { return "a" + Str(row) + Str(m); };
  out_ += "// y = W x + b on series of " + nn + " coefficient(s), one row per quantity; W is Out x In,\n"
          "// row-major (PyTorch's nn.Linear.weight); the bias acts on the value (coefficient 0).\n"
          "// Each finished row goes to store(r, y_r) (Scalar (&)[" + nn + "]), so that the caller applies\n"
          "// the activation and the skip connection while the row is in registers. Rows are\n"
          "// computed " + bs + " at a time with one accumulator per row and coefficient (each weight and\n"
          "// input loaded once per block, the sums side by side), inputs two at a time; every sum\n"
          "// runs over the inputs in order, as in the template model, and the bias comes last.\n";
  out_ += "template <std::size_t Out, std::size_t In, class Store>\n";
  out_ += "inline void Linear(const Scalar (&w)[Out * In], const Scalar (&b)[Out],\n"
          "                   const Scalar (&x)[In][" + nn + "], Store&& store) noexcept {\n";
  if (block > 1) {
    out_ += "  constexpr std::size_t kBlocked = Out / " + bs + " * " + bs + ";\n";
    out_ += "  if constexpr (kBlocked > 0) {\n";
    out_ += "    for (std::size_t r = 0; r < kBlocked; r += " + bs + ") {\n";
    out_ += "      const Scalar* w0 = w + r * In;\n";
    for (int i = 1; i < block; ++i)
      out_ += "      const Scalar* w" + Str(i) + " = w" + Str(i - 1) + " + In;\n";
    for (int i = 0; i < block; ++i) {
      std::vector<std::string> inits;
      for (int m = 0; m < coefficients; ++m)
        inits.push_back(acc(i, m) + " = w" + Str(i) + "[0] * x[0][" + Str(m) + "]");
      out_ += SumLine("      Scalar ", inits, ", ", ";");
    }
    const auto body = [&](const std::string& c, const std::string& indent) {
      std::vector<std::string> loads;
      for (int m = 0; m < coefficients; ++m)
        loads.push_back("x" + Str(m) + " = x[" + c + "][" + Str(m) + "]");
      out_ += SumLine(indent + "const Scalar ", loads, ", ", ";");
      for (int i = 0; i < block; ++i) {
        std::vector<std::string> terms;
        for (int m = 0; m < coefficients; ++m)
          terms.push_back(acc(i, m) + " += w" + Str(i) + "[" + c + "] * x" + Str(m) + ";");
        out_ += SumLine(indent, terms, " ", "");
      }
    };
    out_ += "      std::size_t c = 1;\n";
    out_ += "      for (; c + 1 < In; c += 2) {\n";
    out_ += "        {\n";
    body("c", "          ");
    out_ += "        }\n        {\n";
    body("c + 1", "          ");
    out_ += "        }\n      }\n";
    out_ += "      if constexpr (In % 2 == 0) {  // the last input, when In - 1 is odd\n";
    body("In - 1", "        ");
    out_ += "      }\n";
    for (int i = 0; i < block; ++i) {
      std::vector<std::string> values{acc(i, 0) + " + b[r" + (i ? " + " + Str(i) : "") + "]"};
      for (int m = 1; m < coefficients; ++m) values.push_back(acc(i, m));
      out_ += "      {\n";
      out_ += SumLine("        Scalar y[" + nn + "] = {", values, ", ", "};");
      out_ += "        store(r" + (i ? " + " + Str(i) : "") + ", y);\n";
      out_ += "      }\n";
    }
    out_ += "    }\n  }\n";
  }
  out_ += block > 1 ? "  for (std::size_t r = kBlocked; r < Out; ++r) {  // the rows left over, one at a time\n"
                    : "  for (std::size_t r = 0; r < Out; ++r) {\n";
  out_ += "    const Scalar* row = w + r * In;\n";
  for (int m = 0; m < coefficients; ++m)
    out_ += "    Scalar a" + Str(m) + " = row[0] * x[0][" + Str(m) + "];\n";
  out_ += "    for (std::size_t c = 1; c < In; ++c) {\n";
  out_ += "      const Scalar wc = row[c];\n";
  for (int m = 0; m < coefficients; ++m)
    out_ += "      a" + Str(m) + " += wc * x[c][" + Str(m) + "];\n";
  out_ += "    }\n";
  std::vector<std::string> values{"a0 + b[r]"};
  for (int m = 1; m < coefficients; ++m) values.push_back("a" + Str(m));
  out_ += SumLine("    Scalar y[" + nn + "] = {", values, ", ", "};");
  out_ += "    store(r, y);\n";
  out_ += "  }\n}\n\n";
}

// The host form's y = W x + b for layers of `rows` (padded) rows, coefficient-major: one
// overload per size, with one accumulator per row written out, so that the compiler keeps
// them in vector registers (a loop over an accumulator array goes through memory); rows in
// groups of at most 5 vectors.
void HeaderWriter::HostLinearHelper(int rows) {
  const int lanes = opt_.scalar == ScalarType::kFloat ? 4 : 2;
  const int group = 5 * lanes;
  const std::string rs = Str(rows);
  out_ += "// y = W x + b on series of N coefficients, coefficient-major (x[m][c], y[m][r]), for layers\n"
          "// of " + rs + " rows (padding included): wt is W transposed, wt[c * " + rs + " + r] = W[r][c], and\n"
          "// b the bias, both with zeros in padding rows; x holds In inputs (and maybe padding).\n"
          "// Every sum runs over the inputs in order, as in the template model, and the bias comes\n"
          "// last (on the value, m = 0). One accumulator per row (in registers: a loop over an\n"
          "// array of them goes through memory), rows in groups of up to 5 SIMD vectors.\n";
  out_ += "template <std::size_t In, std::size_t N, std::size_t InPadded>\n";
  out_ += "inline void LinearColumns(const Scalar (&wt)[In * " + rs + "], const Scalar (&b)[" + rs +
          "],\n                          const Scalar (&x)[N][InPadded], Scalar (&y)[N][" + rs +
          "]) noexcept {\n";
  out_ += "  static_assert(In >= 1 && In <= InPadded, \"x holds fewer inputs than W has columns\");\n";
  out_ += "  for (std::size_t m = 0; m < N; ++m) {\n";
  out_ += "    const Scalar (&xm)[InPadded] = x[m];\n";
  out_ += "    Scalar (&ym)[" + rs + "] = y[m];\n";
  for (int r0 = 0; r0 < rows; r0 += group) {
    const int r1 = std::min(rows, r0 + group);
    const auto acc = [&](int r) { return "a" + Str(r - r0); };
    out_ += "    {  // rows " + Str(r0) + " to " + Str(r1 - 1) + "\n";
    std::vector<std::string> inits;
    for (int r = r0; r < r1; ++r) inits.push_back(acc(r) + " = wt[" + Str(r) + "] * xm[0]");
    out_ += SumLine("      Scalar ", inits, ", ", ";");
    out_ += "      for (std::size_t c = 1; c < In; ++c) {\n";
    out_ += "        const Scalar* w = wt + c * " + rs + ";\n";
    out_ += "        const Scalar xc = xm[c];\n";
    std::vector<std::string> steps;
    for (int r = r0; r < r1; ++r) steps.push_back(acc(r) + " += w[" + Str(r) + "] * xc;");
    out_ += Statements("        ", steps);
    out_ += "      }\n";
    std::vector<std::string> stores;
    for (int r = r0; r < r1; ++r) stores.push_back("ym[" + Str(r) + "] = " + acc(r) + ";");
    out_ += Statements("      ", stores);
    out_ += "    }\n";
  }
  out_ += "  }\n";
  out_ += "  for (std::size_t r = 0; r < " + rs + "; ++r) y[0][r] += b[r];\n";
  out_ += "}\n\n";
}

void HeaderWriter::WeightArray(const std::string& name, const std::string& shape,
                 const std::vector<double>& values) {
  std::vector<std::string> items;
  items.reserve(values.size());
  for (const double v : values) items.push_back(HexFloat(ToScalar(v, opt_.scalar)) + Suffix(opt_.scalar));
  out_ += "inline constexpr Scalar " + name + "[" + shape + "] = {\n" + Wrap(items, "    ") +
          "};\n";
}

// Rows of a host-form layer: `rows` rounded up to a multiple of a 16-byte SIMD vector (4
// floats, 2 doubles), so that a loop over them leaves none for scalar code; fewer rows than
// a vector holds (a network's output) stay scalar, unpadded.
int HeaderWriter::Padded(int rows) const {
  const int lanes = opt_.scalar == ScalarType::kFloat ? 4 : 2;
  return rows < lanes ? rows : (rows + lanes - 1) / lanes * lanes;
}

// The weights of `layer` transposed (in x out: wt[c * out + r] = W[r][c]) and padded with zero
// rows to Padded(out), for the host form; with padding, the bias padded too (name + "P").
void HeaderWriter::HostLayerArrays(const std::string& weight_name, const std::string& bias_name,
                     const Layer& layer) {
  const int rows = Padded(layer.out);
  const auto literal = [&](double v) {
    return HexFloat(ToScalar(v, opt_.scalar)) + Suffix(opt_.scalar);
  };
  const auto weight = [&](int r, int c) {
    return layer.weight[static_cast<std::size_t>(r) * static_cast<std::size_t>(layer.in) +
                        static_cast<std::size_t>(c)];
  };
  std::vector<std::string> items;
  for (int c = 0; c < layer.in; ++c)
    for (int r = 0; r < rows; ++r) items.push_back(literal(r < layer.out ? weight(r, c) : 0.0));
  out_ += "alignas(16) inline constexpr Scalar " + weight_name + "[" + Str(layer.in) + " * " +
          Str(rows) + "] = {\n" + Wrap(items, "    ") + "};\n";
  if (rows == layer.out) return;
  items.clear();
  for (int r = 0; r < rows; ++r)
    items.push_back(literal(r < layer.out ? layer.bias[static_cast<std::size_t>(r)] : 0.0));
  out_ += "alignas(16) inline constexpr Scalar " + bias_name + "P[" + Str(rows) + "] = {\n" +
          Wrap(items, "    ") + "};\n";
}

void HeaderWriter::Network(const std::string& prefix, const std::string& title,
                           const model::NetworkSpec& net, int in, int out,
                           const std::vector<double>& params, int coefficients, bool time_input) {
  const std::vector<Layer> layers = SliceLayers(net, in, out, params);
  out_ += "// ---- " + title + ": " + NetworkSummary(net, in, out) + "\n";
  std::vector<std::string> host_bias;  // the bias each layer's host form reads
  if (CortexM()) {
    out_ += "// Layers in parameter order; weights out x in, row-major (the file's layout).\n\n";
  } else {
    out_ += "// Layers in parameter order; weights transposed, in x out (column c of W contiguous), rows\n"
            "// padded with zeros to a multiple of a 16-byte vector (and the bias with them, ...P).\n\n";
  }
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const Layer& layer = layers[l];
    const std::string role = l == 0                   ? "entry"
                             : l + 2 < layers.size()  ? "residual block " + Str(static_cast<long long>((l - 1) / static_cast<std::size_t>(net.depth))) +
                                                           ", layer " + Str(static_cast<long long>((l - 1) % static_cast<std::size_t>(net.depth)))
                             : l + 2 == layers.size() ? "exit"
                                                      : "output";
    out_ += "// layer " + Str(static_cast<long long>(l)) + " (" + role + "): " + Str(layer.out) +
            " x " + Str(layer.in) + "\n";
    const std::string weight = "k" + prefix + "W" + Str(static_cast<long long>(l));
    const std::string bias = "k" + prefix + "B" + Str(static_cast<long long>(l));
    if (CortexM()) {
      WeightArray(weight, Str(layer.out) + " * " + Str(layer.in), layer.weight);
      WeightArray(bias, Str(layer.out), layer.bias);
      continue;
    }
    HostLayerArrays(weight + "T", bias, layer);  // with padding, the padded bias too
    const bool padded = Padded(layer.out) != layer.out;
    if (!padded) WeightArray(bias, Str(layer.out), layer.bias);
    host_bias.push_back(padded ? bias + "P" : bias);
  }
  const std::string nn = Str(coefficients);
  out_ += "\n// The " + title + " on series of " + nn + " coefficient(s) (degree " +
          Str(coefficients - 1) + ").\n";
  if (time_input) {
    out_ += "inline void " + prefix + "Generator(const Scalar (&x)[" + Str(in) +
            "], Scalar (&y)[" + Str(out) + "][" + nn + "]) noexcept {\n";
  } else {
    out_ += "inline void " + prefix + "Generator(const Scalar (&x)[" + Str(in) + "][" + nn +
            "], Scalar (&y)[" + Str(out) + "][" + nn + "]) noexcept {\n";
  }
  if (CortexM())
    CortexMNetwork(prefix, net, coefficients, time_input);
  else
    HostNetwork(prefix, net, in, out, layers, host_bias, coefficients, time_input);
  out_ += "}\n\n";
}

// The cortex-m form's forward pass: each layer hands its finished rows to a lambda that applies
// the activation (and the skip connection) and stores them, so that on an in-order core no pass
// over the whole layer follows (a step that would read what it writes, a residual block of
// depth 1, stays a separate pass).
void HeaderWriter::CortexMNetwork(const std::string& prefix, const model::NetworkSpec& net,
                                  int coefficients, bool time_input) {
  const std::string nn = Str(coefficients);
  const auto shape = [&](int rows) { return "[" + Str(rows) + "][" + nn + "]"; };
  const std::string lambda = "[&](std::size_t row, Scalar (&v)[" + nn + "]) noexcept {\n";
  const auto copy = [&](const std::string& indent, const std::string& to) {
    return indent + "for (std::size_t m = 0; m < " + nn + "; ++m) " + to + "[row][m] = v[m];\n";
  };
  const auto linear = [&](const std::string& indent, int l, const std::string& from,
                          const std::string& body) {
    out_ += indent + "Linear(k" + prefix + "W" + Str(l) + ", k" + prefix + "B" + Str(l) + ", " +
            from + ", " + lambda + body + indent + "});\n";
  };
  out_ += "  Scalar h" + shape(net.width) + ";\n";
  if (time_input) {
    out_ += "  LinearTimeInput<" + nn + ">(k" + prefix + "W0, k" + prefix + "B0, x, " + lambda +
            "    SiluLinearArgument(v);\n" + copy("    ", "h") + "  });\n";
  } else {
    linear("  ", 0, "x", "    Silu(v);\n" + copy("    ", "h"));
  }
  if (net.blocks == 0) out_ += "  SiluRows(h);\n";
  int layer = 1;
  for (int b = 0; b < net.blocks; ++b) {
    const bool last_block = b + 1 == net.blocks;
    out_ += "  {  // residual block " + Str(b) + ": h += F(h), F = " + Str(net.depth) +
            " x (Linear -> SiLU)" + (last_block ? ", then h = SiLU(h)" : "") + "\n";
    const bool into_h = net.depth > 1;  // the last layer adds to h itself
    const int buffers = into_h ? std::min(2, net.depth - 1) : std::min(2, net.depth);
    for (int i = 0; i < buffers; ++i) out_ += "    Scalar f" + Str(i) + shape(net.width) + ";\n";
    std::string from = "h";
    for (int d = 0; d < net.depth; ++d, ++layer) {
      if (into_h && d + 1 == net.depth) {
        linear("    ", layer, from, "      Silu(v);\n      for (std::size_t m = 0; m < " + nn +
                                        "; ++m) h[row][m] += v[m];\n" +
                                        (last_block ? "      Silu(h[row]);\n" : ""));
      } else {
        const std::string to = "f" + Str(d % 2);
        linear("    ", layer, from, "      Silu(v);\n" + copy("      ", to));
        from = to;
      }
    }
    if (!into_h) {
      out_ += "    AddTo(h, " + from + ");\n";
      if (last_block) out_ += "    SiluRows(h);\n";
    }
    out_ += "  }\n";
  }
  out_ += "  Scalar e" + shape(net.width / 2) + ";\n";
  linear("  ", layer, "h", "    Silu(v);\n" + copy("    ", "e"));
  linear("  ", layer + 1, "e", copy("    ", "y"));
}

// The host form's forward pass: activations coefficient-major ([coefficient][row], rows padded,
// see Padded()), the transposed weights, and every layer and activation a loop over rows that
// the compiler vectorises.
void HeaderWriter::HostNetwork(const std::string& prefix, const model::NetworkSpec& net, int in,
                               int out, const std::vector<Layer>& layers,
                               const std::vector<std::string>& bias, int coefficients,
                               bool time_input) {
  const std::string nn = Str(coefficients);
  const auto shape = [&](int rows) { return "[" + nn + "][" + Str(Padded(rows)) + "]"; };
  const auto columns = [&](const std::string& indent, int l, const std::string& from,
                           const std::string& to) {
    out_ += indent + "LinearColumns<" + Str(layers[static_cast<std::size_t>(l)].in) + ">(k" +
            prefix + "W" + Str(l) + "T, " + bias[static_cast<std::size_t>(l)] + ", " + from +
            ", " + to + ");\n";
  };
  out_ += "  Scalar h" + shape(net.width) + ";\n";
  if (time_input) {
    out_ += "  LinearTimeInputColumns(k" + prefix + "W0T, " + bias[0] + ", x, h);\n";
    out_ += "  SiluLinearArgumentColumns(h);\n";
  } else {
    out_ += "  Scalar xc[" + nn + "][" + Str(in) + "];\n";
    out_ += "  Transpose(x, xc);\n";
    columns("  ", 0, "xc", "h");
    out_ += "  SiluColumns(h);\n";
  }
  if (net.blocks == 0) out_ += "  SiluColumns(h);\n";
  int layer = 1;
  for (int b = 0; b < net.blocks; ++b) {
    const bool last_block = b + 1 == net.blocks;
    out_ += "  {  // residual block " + Str(b) + ": h += F(h), F = " + Str(net.depth) +
            " x (Linear -> SiLU)" + (last_block ? ", then h = SiLU(h)" : "") + "\n";
    const int buffers = std::min(2, net.depth);
    for (int i = 0; i < buffers; ++i) out_ += "    Scalar f" + Str(i) + shape(net.width) + ";\n";
    std::string from = "h";
    for (int d = 0; d < net.depth; ++d, ++layer) {
      const std::string to = "f" + Str(d % 2);
      columns("    ", layer, from, to);
      out_ += "    SiluColumns(" + to + ");\n";
      from = to;
    }
    out_ += "    AddTo(h, " + from + ");\n";
    if (last_block) out_ += "    SiluColumns(h);\n";
    out_ += "  }\n";
  }
  out_ += "  Scalar e" + shape(net.width / 2) + ";\n";
  columns("  ", layer, "h", "e");
  out_ += "  SiluColumns(e);\n";
  out_ += "  Scalar z" + shape(out) + ";\n";
  columns("  ", layer + 1, "e", "z");
  out_ += "  Transpose(z, y);\n";
}

}  // namespace hion::codegen::detail
