// A broken invariant is a bug, not a recoverable error: abort loudly with file:line.
// RA_CHECK_EQ(a, b) and its siblings also print both values, so the abort says what the
// two sides were, not only that they differed.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#define RA_CHECK(cond)                                                              \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

#define RA_CHECK_MSG(cond, msg)                                                          \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: check failed: %s (%s)\n", __FILE__, __LINE__, #cond, \
                   msg);                                                                 \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

namespace ra::check_detail {

// Out of line from the macro so the comparison's operands are evaluated once.
template <class A, class B>
[[noreturn]] void FailCompare(const char* file, int line, const char* expr, const A& a, const B& b) {
  std::ostringstream values;
  values << a << " vs " << b;
  std::fprintf(stderr, "%s:%d: check failed: %s (%s)\n", file, line, expr, values.str().c_str());
  std::abort();
}

}  // namespace ra::check_detail

#define RA_CHECK_OP_(a, op, b)                                                             \
  do {                                                                                     \
    const auto& ra_check_a_ = (a);                                                         \
    const auto& ra_check_b_ = (b);                                                         \
    if (!(ra_check_a_ op ra_check_b_)) {                                                   \
      ::ra::check_detail::FailCompare(__FILE__, __LINE__, #a " " #op " " #b, ra_check_a_, \
                                      ra_check_b_);                                        \
    }                                                                                      \
  } while (0)

#define RA_CHECK_EQ(a, b) RA_CHECK_OP_(a, ==, b)
#define RA_CHECK_NE(a, b) RA_CHECK_OP_(a, !=, b)
#define RA_CHECK_LT(a, b) RA_CHECK_OP_(a, <, b)
#define RA_CHECK_LE(a, b) RA_CHECK_OP_(a, <=, b)
#define RA_CHECK_GT(a, b) RA_CHECK_OP_(a, >, b)
#define RA_CHECK_GE(a, b) RA_CHECK_OP_(a, >=, b)
