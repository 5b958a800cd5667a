// A broken invariant is a bug, not a recoverable error: abort loudly with file:line.
#pragma once

#include <cstdio>
#include <cstdlib>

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
