#pragma once
// The three kinds of check (see docs/conventions.md):
//   LEGD_DASSERT(cond)  debug-only assert, for preconditions on hot paths;
//   LEGD_CHECK(cond)    always on: a broken invariant stops the process with a message;
//   exceptions          (std::invalid_argument and friends) for bad user input, never here.

#include <cassert>
#include <cstdio>
#include <cstdlib>

#define LEGD_DASSERT(cond) assert(cond)

#define LEGD_CHECK(cond)                                                              \
  do {                                                                                \
    if (!(cond)) [[unlikely]] {                                                       \
      std::fprintf(stderr, "%s:%d: invariant broken: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                   \
    }                                                                                 \
  } while (false)
