/* The layout of plugin_api.h as a C11 compiler sees it (see abi_layout.h). */
#include "abi_layout.h"

size_t legd_test_c_layout(size_t* out, size_t capacity) {
  size_t n = 0;
#define LEGD_TEST_STORE(expr)        \
  if (n < capacity) out[n] = (expr); \
  ++n;
  LEGD_TEST_LAYOUT(LEGD_TEST_STORE)
#undef LEGD_TEST_STORE
  return n;
}

const char* legd_test_c_layout_name(size_t index) {
  static const char* const names[] = {
#define LEGD_TEST_NAME(expr) #expr,
      LEGD_TEST_LAYOUT(LEGD_TEST_NAME)
#undef LEGD_TEST_NAME
  };
  return index < sizeof(names) / sizeof(names[0]) ? names[index] : "?";
}
