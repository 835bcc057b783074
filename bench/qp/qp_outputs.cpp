// Records legd::qp's answers on the bench_qp sequences (cold and warm), or compares two
// records: the check that a change of the solver's arithmetic left its answers unchanged.
//
//   qp_outputs record <file>
//   qp_outputs compare <a> <b>   # exit 1 if a status differs or x, y differ by > 1e-9
//
// Per solve: status, iterations, active-set size, x, y_in, y_bound. Differences are
// |a - b| / max(1, |a|_inf) per vector.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "qp_sequences.hpp"

namespace {

using legd::qp::Problem;
using legd::qp::Solver;
using legd::qp::Start;

void put(std::ostream& o, const Eigen::Ref<const Eigen::VectorXd>& x) {
  char buf[40];
  o << ' ' << x.size();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    std::snprintf(buf, sizeof buf, " %.17g", x[i]);
    o << buf;
  }
}

int record(const std::string& file) {
  std::ofstream out(file);
  const std::vector<Problem> sets[] = {legd::qp::bench::wbc_sequence(), legd::qp::bench::random_sequence()};
  long count = 0;
  for (const auto& ps : sets) {
    for (const Start start : {Start::kCold, Start::kWarm}) {
      Solver solver({12, 0, 20});
      for (const Problem& p : ps) {
        const legd::qp::Status s = solver.solve(p, start);
        out << static_cast<int>(s) << ' ' << solver.iterations() << ' ' << solver.num_active();
        if (s == legd::qp::Status::kOptimal) {
          put(out, solver.x());
          put(out, solver.y_in());
          put(out, solver.y_bound());
        }
        out << '\n';
        ++count;
      }
    }
  }
  std::printf("recorded %ld solves to %s\n", count, file.c_str());
  return 0;
}

int compare(const std::string& fa, const std::string& fb) {
  std::ifstream a(fa), b(fb);
  std::string la, lb;
  long solves = 0, status_diff = 0, iter_diff = 0;
  double worst = 0.0;
  while (std::getline(a, la)) {
    if (!std::getline(b, lb)) {
      std::printf("b is shorter\n");
      return 1;
    }
    ++solves;
    std::istringstream sa(la), sb(lb);
    int st_a, st_b, it_a, it_b, q_a, q_b;
    sa >> st_a >> it_a >> q_a;
    sb >> st_b >> it_b >> q_b;
    if (st_a != st_b) {
      ++status_diff;
      continue;
    }
    if (it_a != it_b || q_a != q_b) ++iter_diff;
    for (int v = 0; v < 3 && st_a == 0; ++v) {
      long n_a, n_b;
      sa >> n_a;
      sb >> n_b;
      std::vector<double> xa(static_cast<std::size_t>(n_a)), xb(static_cast<std::size_t>(n_b));
      for (double& x : xa) sa >> x;
      for (double& x : xb) sb >> x;
      double scale = 1.0, diff = 0.0;
      for (std::size_t i = 0; i < xa.size() && i < xb.size(); ++i) {
        scale = std::max(scale, std::abs(xa[i]));
        diff = std::max(diff, std::abs(xa[i] - xb[i]));
      }
      worst = std::max(worst, diff / scale);
    }
  }
  const bool ok = status_diff == 0 && worst <= 1e-9;
  std::printf("%ld solves; status differs %ld; iterations/active count differ %ld; max relative "
              "difference of x, y %.3g: %s\n",
              solves, status_diff, iter_diff, worst, ok ? "EQUIVALENT" : "DIFFERENT");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "record" && argc >= 3) return record(argv[2]);
  if (mode == "compare" && argc >= 4) return compare(argv[2], argv[3]);
  std::fprintf(stderr, "usage: qp_outputs record <file> | compare <a> <b>\n");
  return 2;
}
