// hion-normal-equations — the linear algebra of one Levenberg–Marquardt iteration, alone: forming
// the normal matrix JᵀJ of a dense Jacobian and factoring it (Cholesky), by each candidate.
//
//   hion-normal-equations [--params 1611,2413,5779] [--residuals 5000,15000] [--repeats 3]
//                                                                  (--help: the flags, defaults)
//
// J is row-major, residuals × params, as the trainer's cost functions write it. Candidates:
//
//   eigen        what Ceres' DENSE_NORMAL_CHOLESKY runs with its EIGEN dense library:
//                selfadjointView<Upper>().rankUpdate(Jᵀ), then Eigen::LLT (one thread; Eigen
//                as Debian's Ceres and this build compile it, SSE2);
//   blas64 / t   OpenBLAS dsyrk/dgemm over column panels and a blocked Cholesky (dpotrf,
//                dtrsm, dsyrk, dgemm over column blocks), both on t threads (dense_blas.h: the
//                CPU's own kernels, chosen at run time; the same bits for any t);
//   blas32 / t   the same in single precision (ssyrk + spotrf) of J cast to float: mixed
//                precision, with the cast's time included.
//
// Prints one JSON object per line: candidate, threads, residuals, params, median seconds of the
// product and of the factorisation, GFLOP/s of the product (m·n² flops), and for the float path
// the largest relative difference of its normal matrix from the double one.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "hion/bench/arguments.h"
#include "hion/model/resources.h"
#include "hion/train/dense_blas.h"

namespace {

using Clock = std::chrono::steady_clock;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;


template <class F>
double MedianSeconds(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void Print(const char* candidate, int threads, int m, int n, double product, double factor,
           double max_rel_diff) {
  const double gflops = double(m) * n * n / product * 1e-9;
  std::printf("{\"candidate\": \"%s\", \"threads\": %d, \"residuals\": %d, \"params\": %d, "
              "\"product_s\": %.4g, \"cholesky_s\": %.4g, \"product_gflops\": %.3g",
              candidate, threads, m, n, product, factor, gflops);
  if (max_rel_diff >= 0) std::printf(", \"max_rel_diff\": %.3g", max_rel_diff);
  std::printf("}\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> params = {1611, 2413, 5779}, residuals = {5000, 15000};
  int repeats = 3;
  hion::cli::ToolInfo info("hion-normal-equations",
      "Times forming and factoring the normal matrix of a dense Jacobian, per candidate.", R"(
For every size (--residuals x --params, a random row-major J as the trainer writes it), forms
JᵀJ and factors it with each candidate: "eigen" (what Ceres' DENSE_NORMAL_CHOLESKY runs),
"blas64" on 1 and 2 threads (OpenBLAS over column panels and a blocked Cholesky, dense_blas.h),
"blas32" (the same in single precision, mixed precision's path). Prints one JSON object per
line: candidate, threads, sizes, median seconds of the product and of the factorisation,
GFLOP/s of the product, and for blas32 the largest relative difference from the double normal
matrix. Tables: bench/README.md.)");
  info.examples = {"hion-normal-equations --params 2413 --residuals 15000 --repeats 5"};
  info.success = "every measurement was printed";
  hion::cli::Tool tool(info);
  tool.Add(hion::cli::Value("--params", "LIST", "columns of J (weights), each in [1, 20000]",
                            hion::bench::IntegerList(1, 20000, &params)).Default("1611,2413,5779"));
  tool.Add(hion::cli::Value("--residuals", "LIST", "rows of J, each in [1, 1000000]",
                            hion::bench::IntegerList(1, 1000000, &residuals)).Default("5000,15000"));
  tool.Add(hion::cli::Value("--repeats", "N", "repetitions, the median is printed, in [1, 1000]",
                            hion::cli::IntegerIn(1, 1000, &repeats, "{flag}: expected an integer in [1, 1000]; found '{value}'"))
               .Default("3"));
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  for (int n : params)
    for (int m : residuals) {
      // J in double and float, the normal matrices in double (two) and float.
      const double bytes = 12.0 * m * n + 20.0 * n * n;
      std::string error;
      if (!hion::model::CheckMemory(bytes, "a " + std::to_string(m) + " x " + std::to_string(n) + " Jacobian", &error))
        return tool.Fail(error);
    }
  for (int n : params) {
    for (int m : residuals) {
      RowMajor jacobian = RowMajor::Random(m, n);
      Eigen::MatrixXd normal(n, n);
      // Eigen, as Ceres.
      const double eigen_product = MedianSeconds(repeats, [&] {
        normal.setZero();
        normal.selfadjointView<Eigen::Upper>().rankUpdate(jacobian.transpose());
      });
      normal.diagonal().array() += double(m);  // well conditioned, as LM's damping makes it
      Eigen::MatrixXd reference = normal;
      const double eigen_factor = MedianSeconds(repeats, [&] {
        Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> llt(normal);
        if (llt.info() != Eigen::Success) std::abort();
      });
      Print("eigen", 1, m, n, eigen_product, eigen_factor, -1);

      for (int threads : {1, 2}) {
        Eigen::MatrixXd c(n, n);
        const double product = MedianSeconds(repeats, [&] {
          hion::train::NormalMatrixUpper(jacobian.data(), m, n, c.data(), threads);
        });
        const double factor = MedianSeconds(repeats, [&] {
          Eigen::MatrixXd f = reference;
          if (!hion::train::CholeskyUpper(f.data(), n, threads)) std::abort();
        });
        Print("blas64", threads, m, n, product, factor, -1);

        Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jf;
        Eigen::MatrixXf cf(n, n);
        const double product32 = MedianSeconds(repeats, [&] {
          jf = jacobian.cast<float>();
          hion::train::NormalMatrixUpper(jf.data(), m, n, cf.data(), threads);
        });
        const Eigen::MatrixXf reference32 = reference.cast<float>();
        const double factor32 = MedianSeconds(repeats, [&] {
          Eigen::MatrixXf f = reference32;
          if (!hion::train::CholeskyUpper(f.data(), n, threads)) std::abort();
        });
        double diff = 0.0;
        for (int col = 0; col < n; ++col)
          for (int row = 0; row <= col; ++row)
            diff = std::max(diff, std::abs(double(cf(row, col)) - c(row, col)) /
                                      std::sqrt(c(row, row) * c(col, col)));
        Print("blas32", threads, m, n, product32, factor32, diff);
      }
    }
  }
  return 0;
}
