// What the harnesses of fuzz/ share: FUZZ_CHECK(condition, what) for the properties a harness asserts on an
// accepted input. A failed check prints what was expected and aborts, which libFuzzer reports as a crash and
// saves the input for.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#define FUZZ_CHECK(condition, what)                                                                        \
  do {                                                                                                    \
    if (!(condition)) {                                                                                   \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed: %s\n", __FILE__, __LINE__, #condition,          \
                   std::string(what).c_str());                                                            \
      std::abort();                                                                                       \
    }                                                                                                     \
  } while (false)
