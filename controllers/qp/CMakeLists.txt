# legd::qp: dense strictly convex QP solver (Goldfarb-Idnani dual active set), Eigen only.
# See README.md and docs/qp.md.
legd_add_library(qp STATIC
  SOURCES src/problem.cpp src/solver.cpp src/constraints.cpp src/dual_method.cpp
          src/factorization.cpp
  DEPS Eigen3::Eigen)
