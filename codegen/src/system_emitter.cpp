// HeaderWriter's control definition F_u (header_writer.h): the graph recorded from the system
// header (expression.h), written out on series, and the series rules it uses.
#include <map>
#include <set>

#include "header_writer.h"
#include "templates.h"
#include "text.h"

namespace hion::codegen::detail {
namespace {

using text::ShortestDecimal;
using text::Str;

struct SeriesRule {
  const char* name;
  std::vector<const char*> needs;  ///< rules its text calls
  const char* const* text;         ///< codegen/templates/series/*.h
};

// Series rules for F_u (runtime/include/hion/taylor.h, docs/method.md §4), keyed by name, in the
// order they are emitted.
const std::vector<SeriesRule>& SeriesRules() {
  static const std::vector<SeriesRule> rules = {
      {"Neg", {}, &templates::series_neg},
      {"Add", {}, &templates::series_add},
      {"Sub", {}, &templates::series_sub},
      {"AddConstant", {}, &templates::series_add_constant},
      {"ConstantMinus", {}, &templates::series_constant_minus},
      {"Scale", {}, &templates::series_scale},
      {"DivideByConstant", {}, &templates::series_divide_by_constant},
      {"Mul", {}, &templates::series_mul},
      {"Div", {}, &templates::series_div},
      {"ConstantDivide", {}, &templates::series_constant_divide},
      {"Exp", {}, &templates::series_exp},
      {"Log", {}, &templates::series_log},
      {"Sigmoid", {}, &templates::series_sigmoid},
      {"Tanh", {}, &templates::series_tanh},
      {"SinCos", {}, &templates::series_sin_cos},
      {"Sin", {"SinCos"}, &templates::series_sin},
      {"Cos", {"SinCos"}, &templates::series_cos},
      {"Pow", {"Mul"}, &templates::series_pow},
  };
  return rules;
}

}  // namespace

// F_u nodes the outputs need, and a non-finite folded constant is an error.
bool HeaderWriter::CheckControlGraph(std::string* error) {
  const auto& nodes = sys_.tape.nodes();
  needed_.assign(nodes.size(), false);
  for (const int c : sys_.control) needed_[static_cast<std::size_t>(c)] = true;
  for (std::size_t i = nodes.size(); i-- > 0;) {
    if (!needed_[i]) continue;
    const Node& node = nodes[i];
    if (node.a >= 0) needed_[static_cast<std::size_t>(node.a)] = true;
    if (node.b >= 0) needed_[static_cast<std::size_t>(node.b)] = true;
    if (node.op == Op::kConstant && !text::FitsScalar(node.value, opt_.scalar)) {
      *error = "the control definition F_u of " + sys_.name + " with this file's constants "
               "contains a constant that is not finite in " + ScalarName() + " (" +
               ShortestDecimal(node.value) + ")";
      return false;
    }
    if (node.op == Op::kInput && (node.n < 0 || node.n > p_ * (k_ + 1))) {
      *error = "internal: F_u of " + sys_.name + " reads an unknown input";
      return false;
    }
  }
  return true;
}

void HeaderWriter::FuHelpers() {
  std::set<std::string> used;
  const auto& nodes = sys_.tape.nodes();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!needed_[i]) continue;
    const Node& node = nodes[i];
    const bool ca = node.a >= 0 && sys_.tape.IsConstant(node.a);
    const bool cb = node.b >= 0 && sys_.tape.IsConstant(node.b);
    switch (node.op) {
      case Op::kNeg: used.insert("Neg"); break;
      case Op::kAdd: used.insert(ca || cb ? "AddConstant" : "Add"); break;
      case Op::kSub: used.insert(cb ? "AddConstant" : ca ? "ConstantMinus" : "Sub"); break;
      case Op::kMul: used.insert(ca || cb ? "Scale" : "Mul"); break;
      case Op::kDiv: used.insert(cb ? "DivideByConstant" : ca ? "ConstantDivide" : "Div"); break;
      case Op::kExp: used.insert("Exp"); break;
      case Op::kLog: used.insert("Log"); break;
      case Op::kSigmoid: used.insert("Sigmoid"); break;
      case Op::kTanh: used.insert("Tanh"); break;
      case Op::kSin: used.insert(HasPair(static_cast<int>(i)) ? "SinCos" : "Sin"); break;
      case Op::kCos: used.insert(HasPair(static_cast<int>(i)) ? "SinCos" : "Cos"); break;
      case Op::kPow: used.insert("Pow"); break;
      case Op::kInput:
      case Op::kConstant: break;
    }
  }
  // Dependencies, then emit in the table's order (deterministic).
  for (bool grew = true; grew;) {
    grew = false;
    for (const SeriesRule& rule : SeriesRules())
      if (used.count(rule.name))
        for (const char* need : rule.needs) grew |= used.insert(need).second;
  }
  bool any = false;
  for (const SeriesRule& rule : SeriesRules()) {
    if (!used.count(rule.name)) continue;
    if (!any) out_ += "// Series rules used by the control definition F_u.\n";
    any = true;
    out_ += *rule.text;
    out_ += "\n";
  }
}

// Whether the sin/cos node i has its partner (cos/sin of the same argument) needed too.
bool HeaderWriter::HasPair(int i) const {
  const auto& nodes = sys_.tape.nodes();
  const Node& node = nodes[static_cast<std::size_t>(i)];
  const Op partner = node.op == Op::kSin ? Op::kCos : Op::kSin;
  for (std::size_t j = 0; j < nodes.size(); ++j)
    if (needed_[j] && nodes[j].op == partner && nodes[j].a == node.a) return true;
  return false;
}

// Stage 3: F_u from the recorded graph, on series of nu_ coefficients.
void HeaderWriter::ControlDefinition() {
  std::string& o = out_;
  const auto& nodes = sys_.tape.nodes();
  const std::string nu = Str(nu_);
  o += "\n  // Stage 3: control definition u = F_u(t_hat, x_h, x_h', ..., x_h^(k)) of " +
       sys_.name + ",\n  // recorded from its Control<T>(), on series of degree " +
       Str(control_degree_) + ".\n";
  // Inputs.
  std::map<int, std::string> name;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!needed_[i] || nodes[i].op != Op::kInput) continue;
    const int input = nodes[i].n;
    if (input == 0) {
      name[static_cast<int>(i)] = "tseries";
      o += "  const Scalar tseries[" + nu + "] = {t_hat";
      for (int m = 1; m <= control_degree_; ++m) o += ", " + Lit(m == 1 ? 1.0 : 0.0);
      o += "};  // t_hat + e\n";
    } else {
      const int j = input - 1, d = j / p_, prim = j % p_;
      const std::string var = "xbar" + Str(j);
      name[static_cast<int>(i)] = var;
      o += "  Scalar " + var + "[" + nu + "];  // d^" + Str(d) + " q_" + Str(prim) + " / dt^" +
           Str(d) + "\n";
      for (int m = 0; m <= control_degree_; ++m)
        o += "  " + var + "[" + Str(m) + "] = " +
             Times(Rising(m, d), "qh[" + Str(prim) + "][" + Str(m + d) + "]") + ";\n";
    }
  }
  const auto lit = [&](int node) { return Lit(nodes[static_cast<std::size_t>(node)].value); };
  std::map<int, std::string> sincos;  // argument node -> emitted pair prefix
  for (std::size_t idx = 0; idx < nodes.size(); ++idx) {
    if (!needed_[idx]) continue;
    const Node& node = nodes[idx];
    if (node.op == Op::kInput || node.op == Op::kConstant) continue;
    const int i = static_cast<int>(idx);
    const std::string var = "v" + Str(i);
    const bool ca = node.a >= 0 && sys_.tape.IsConstant(node.a);
    const bool cb = node.b >= 0 && sys_.tape.IsConstant(node.b);
    const std::string a = node.a >= 0 && !ca ? name[node.a] : "";
    const std::string b = node.b >= 0 && !cb ? name[node.b] : "";
    std::string call;
    switch (node.op) {
      case Op::kNeg: call = "Neg(" + a + ", " + var + ")"; break;
      case Op::kAdd:
        call = ca ? "AddConstant(" + b + ", " + lit(node.a) + ", " + var + ")"
             : cb ? "AddConstant(" + a + ", " + lit(node.b) + ", " + var + ")"
                  : "Add(" + a + ", " + b + ", " + var + ")";
        break;
      case Op::kSub:
        call = cb ? "AddConstant(" + a + ", " + Lit(-nodes[static_cast<std::size_t>(node.b)].value) + ", " + var + ")"
             : ca ? "ConstantMinus(" + lit(node.a) + ", " + b + ", " + var + ")"
                  : "Sub(" + a + ", " + b + ", " + var + ")";
        break;
      case Op::kMul:
        call = ca ? "Scale(" + b + ", " + lit(node.a) + ", " + var + ")"
             : cb ? "Scale(" + a + ", " + lit(node.b) + ", " + var + ")"
                  : "Mul(" + a + ", " + b + ", " + var + ")";
        break;
      case Op::kDiv:
        call = cb ? "DivideByConstant(" + a + ", " + lit(node.b) + ", " + var + ")"
             : ca ? "ConstantDivide(" + lit(node.a) + ", " + b + ", " + var + ")"
                  : "Div(" + a + ", " + b + ", " + var + ")";
        break;
      case Op::kExp: call = "Exp(" + a + ", " + var + ")"; break;
      case Op::kLog: call = "Log(" + a + ", " + var + ")"; break;
      case Op::kSigmoid: call = "Sigmoid(" + a + ", " + var + ")"; break;
      case Op::kTanh: call = "Tanh(" + a + ", " + var + ")"; break;
      case Op::kSin:
      case Op::kCos:
        if (HasPair(i)) {
          auto it = sincos.find(node.a);
          if (it == sincos.end()) {
            const std::string pair = "sc" + Str(node.a);
            o += "  Scalar " + pair + "_sin[" + nu + "], " + pair + "_cos[" + nu + "];\n";
            o += "  detail::SinCos(" + a + ", " + pair + "_sin, " + pair + "_cos);\n";
            it = sincos.emplace(node.a, pair).first;
          }
          name[i] = it->second + (node.op == Op::kSin ? "_sin" : "_cos");
          continue;
        }
        call = std::string(node.op == Op::kSin ? "Sin(" : "Cos(") + a + ", " + var + ")";
        break;
      case Op::kPow: call = "Pow(" + a + ", " + Str(node.n) + ", " + var + ")"; break;
      case Op::kInput:
      case Op::kConstant: break;
    }
    name[i] = var;
    o += "  Scalar " + var + "[" + nu + "];\n";
    o += "  detail::" + call + ";\n";
  }
  o += "  Scalar u[" + Str(m_) + "][" + nu + "];\n";
  for (int c = 0; c < m_; ++c) {
    const int node = sys_.control[static_cast<std::size_t>(c)];
    for (int m = 0; m <= control_degree_; ++m) {
      std::string value;
      if (sys_.tape.IsConstant(node)) value = m == 0 ? lit(node) : Lit(0.0);
      else value = name[node] + "[" + Str(m) + "]";
      o += "  u[" + Str(c) + "][" + Str(m) + "] = " + value + ";\n";
    }
  }
}

}  // namespace hion::codegen::detail
