// The encoder's three matrix-product shapes, timed on one thread with the
// Eigen the Core is built with and, when built with ANIMGC_GEMM_CBLAS, with
// the CBLAS it links (OpenBLAS): which GEMM measures faster (issue 19).
//
//     gemm_bench [POINTS FRAMES]      (default 15625 222, the jump size)
//
// Prints one JSON line per shape: seconds per product (best of 5) and
// GFLOP/s for each engine, and the largest difference between their results.
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>

#ifdef ANIMGC_GEMM_CBLAS
#include <cblas.h>
#endif

namespace
{
double BestSeconds(const std::function<void()>& product)
{
  double best = std::numeric_limits<double>::infinity();
  for (int run = 0; run < 5; ++run)
  {
    const auto start = std::chrono::steady_clock::now();
    product();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

/// c = a^T b (transposeA) or a b, by Eigen and by CBLAS; prints the line.
void Shape(const std::string& name, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, bool transposeA)
{
  const Eigen::Index m = transposeA ? a.cols() : a.rows(), k = transposeA ? a.rows() : a.cols(), n = b.cols();
  const double flops = 2.0 * static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k);
  Eigen::MatrixXd eigen(m, n);
  const double eigenSeconds = BestSeconds(
    [&]()
    {
      if (transposeA)
      {
        eigen.noalias() = a.transpose() * b;
      }
      else
      {
        eigen.noalias() = a * b;
      }
    });
  std::printf("{\"shape\": \"%s\", \"m\": %ld, \"n\": %ld, \"k\": %ld, \"eigen_seconds\": %.4f, \"eigen_gflops\": %.2f",
    name.c_str(), static_cast<long>(m), static_cast<long>(n), static_cast<long>(k), eigenSeconds,
    flops / eigenSeconds * 1e-9);
#ifdef ANIMGC_GEMM_CBLAS
  Eigen::MatrixXd blas(m, n);
  const double blasSeconds = BestSeconds(
    [&]()
    {
      cblas_dgemm(CblasColMajor, transposeA ? CblasTrans : CblasNoTrans, CblasNoTrans, static_cast<int>(m),
        static_cast<int>(n), static_cast<int>(k), 1.0, a.data(), static_cast<int>(a.rows()), b.data(),
        static_cast<int>(b.rows()), 0.0, blas.data(), static_cast<int>(m));
    });
  std::printf(", \"cblas_seconds\": %.4f, \"cblas_gflops\": %.2f, \"eigen_over_cblas\": %.2f, \"max_difference\": %.3g",
    blasSeconds, flops / blasSeconds * 1e-9, eigenSeconds / blasSeconds, (eigen - blas).cwiseAbs().maxCoeff());
#endif
  std::printf("}\n");
}
}

int main(int argc, char* argv[])
{
  const Eigen::Index points = argc > 2 ? std::atol(argv[1]) : 15625;
  const Eigen::Index columns = 3 * (argc > 2 ? std::atol(argv[2]) : 222);
  std::srand(7);
  const Eigen::MatrixXd trajectories = Eigen::MatrixXd::Random(points, columns);
  // Gram matrix of the trajectories (PCA's spectrum, a cluster's analysis).
  Shape("gram", trajectories, trajectories, true);
  // Coefficients on 35 basis vectors (the coefficient fit).
  Shape("coefficients", trajectories, Eigen::MatrixXd::Random(columns, 35), false);
  // The subtractive clustering's block of 512 candidates x 8,192 sources in 75 dimensions.
  Shape("potentials", Eigen::MatrixXd::Random(75, 512), Eigen::MatrixXd::Random(75, 8192), true);
  return 0;
}
