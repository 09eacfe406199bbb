// The zero-phase filter and the bounded least squares against scipy
// (python3-scipy): butter, filtfilt and optimize.nnls as independent oracles.
// A missing scipy fails these tests; it does not skip them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "lindelta/identify/bounded_lsq.hpp"
#include "lindelta/identify/filter.hpp"

using namespace lindelta::identify;
namespace fs = std::filesystem;

namespace {

std::string python() {
  const char* env = std::getenv("LINDELTA_PYTHON");
  if (env && *env) return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("lindelta-scipy-{}", ::getpid());
  fs::create_directories(dir);
  return dir / name;
}

// Runs the oracle on a batch of cases (one line each; one interpreter start,
// scipy is slow to import); fails the test (with scipy's error) if it cannot.
bool oracle(const std::string& cases) {
  const fs::path batch = scratch("batch.txt");
  std::ofstream(batch) << cases;
  const std::string script = std::string(LINDELTA_SOURCE_DIR) + "/tests/identify/scipy_oracle.py";
  std::string cmd = "'";
  cmd.append(python()).append("' '").append(script).append("' '").append(batch.string()).append("'");
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << " failed: python3-scipy is needed (tools/setup.sh installs it)";
  return rc == 0;
}

std::vector<std::vector<double>> read_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::vector<double> r;
    double v;
    while (ss >> v) r.push_back(v);
    if (!r.empty()) rows.push_back(r);
  }
  return rows;
}

std::vector<double> test_signal(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    x[k] = 0.6 + 0.1 * std::sin(2 * M_PI * 0.7 * t) + 0.02 * std::cos(2 * M_PI * 9 * t) + noise(rng);
  }
  return x;
}

}  // namespace

TEST(ScipyOracle, ButterworthCoefficients) {
  const std::vector<std::pair<int, double>> cases{{2, 50.0}, {4, 20.0}, {4, 5.0}, {6, 30.0}, {3, 200.0}};
  std::string batch;
  for (std::size_t c = 0; c < cases.size(); ++c)
    batch += fmt::format("butter {} {} 1000 {}\n", cases[c].first, cases[c].second, scratch(fmt::format("butter{}.txt", c)).string());
  ASSERT_TRUE(oracle(batch));
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto [order, cutoff] = cases[c];
    const auto rows = read_rows(scratch(fmt::format("butter{}.txt", c)));
    ASSERT_EQ(rows.size(), 2u);
    const IirFilter f = butterworth_lowpass(order, cutoff, 1000.0);
    ASSERT_EQ(f.b.size(), rows[0].size());
    ASSERT_EQ(f.a.size(), rows[1].size());
    for (std::size_t k = 0; k < f.b.size(); ++k) EXPECT_NEAR(f.b[k], rows[0][k], 1e-12 * std::abs(rows[0][k]) + 1e-18) << order;
    for (std::size_t k = 0; k < f.a.size(); ++k) EXPECT_NEAR(f.a[k], rows[1][k], 1e-12 * std::abs(rows[1][k]) + 1e-15) << order;
  }
}

TEST(ScipyOracle, FiltfiltMatches) {
  const std::vector<std::tuple<int, double, std::size_t>> cases{
      {4, 20.0, 3000}, {2, 50.0, 500}, {4, 5.0, 2000}, {6, 40.0, 22}};
  std::string batch;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto [order, cutoff, n] = cases[c];
    std::ofstream f(scratch(fmt::format("x{}.txt", c)));
    f.precision(17);
    for (double v : test_signal(n, static_cast<unsigned>(order * 100 + n))) f << v << "\n";
    batch += fmt::format("filtfilt {} {} 1000 {} {}\n", order, cutoff, scratch(fmt::format("x{}.txt", c)).string(),
                         scratch(fmt::format("y{}.txt", c)).string());
  }
  ASSERT_TRUE(oracle(batch));
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto [order, cutoff, n] = cases[c];
    const std::vector<double> x = test_signal(n, static_cast<unsigned>(order * 100 + n));
    const auto rows = read_rows(scratch(fmt::format("y{}.txt", c)));
    ASSERT_EQ(rows.size(), n);
    const std::vector<double> y = filtfilt(butterworth_lowpass(order, cutoff, 1000.0), x);
    ASSERT_EQ(y.size(), n);
    double worst = 0;
    for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(y[k] - rows[k][0]));
    EXPECT_LT(worst, 1e-8) << "order " << order << ", cutoff " << cutoff << " Hz, " << n << " samples";
  }
}

TEST(ScipyOracle, NnlsMatches) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::MatrixXd> As;
  std::vector<Eigen::VectorXd> bs;
  std::string batch;
  for (int trial = 0; trial < 6; ++trial) {
    const int m = 40 + 30 * trial, n = 4 + 3 * trial;
    Eigen::MatrixXd A(m, n);
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = g(rng) * (1.0 + j);  // unequal column scales
      b[i] = g(rng) * 3.0;
    }
    As.push_back(A);
    bs.push_back(b);
    const fs::path in = scratch(fmt::format("nnls_in{}.txt", trial));
    batch += fmt::format("nnls {} {}\n", in.string(), scratch(fmt::format("nnls_out{}.txt", trial)).string());
    {
      std::ofstream f(in);
      f.precision(17);
      f << m << " " << n << "\n";
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) f << A(i, j) << " ";
        f << "\n";
      }
      for (int i = 0; i < m; ++i) f << b[i] << " ";
      f << "\n";
    }
  }
  ASSERT_TRUE(oracle(batch));
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::MatrixXd& A = As[static_cast<std::size_t>(trial)];
    const Eigen::VectorXd& b = bs[static_cast<std::size_t>(trial)];
    const int n = static_cast<int>(A.cols());
    const auto rows = read_rows(scratch(fmt::format("nnls_out{}.txt", trial)));
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(n));
    const BoundedLsq r = nnls(A, b);
    EXPECT_TRUE(r.converged);
    int active = 0;
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(r.x[j], rows[static_cast<std::size_t>(j)][0], 1e-9) << "trial " << trial << ", x" << j;
      active += r.at_bound[static_cast<std::size_t>(j)];
    }
    EXPECT_GT(active, 0) << "trial " << trial << ": the bounds should bind somewhere in a random problem";
  }
}
