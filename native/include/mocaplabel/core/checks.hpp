// Index checks that are compiled in where bugs are hunted (the sanitize and
// debug builds, MOCAPLABEL_BOUNDS_CHECKS) and cost nothing in a release build.
// An index read from a history, a table or arithmetic that falls outside its
// array is a bug of the labeler, not of the input: a checked build stops at
// once, naming the place, rather than reading a neighbour's memory.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace mocaplabel {

[[noreturn]] inline void index_check_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "mocaplabel: index check failed: %s (%s:%d)\n", condition, file, line);
  std::abort();
}

}  // namespace mocaplabel

#if defined(MOCAPLABEL_BOUNDS_CHECKS)
#define MOCAPLABEL_CHECK_INDEX(condition) \
  ((condition) ? static_cast<void>(0) : ::mocaplabel::index_check_failed(#condition, __FILE__, __LINE__))
#else
#define MOCAPLABEL_CHECK_INDEX(condition) static_cast<void>(0)
#endif
