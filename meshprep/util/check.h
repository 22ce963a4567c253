// CHECK macros that print the values involved (pbrt style). CHECK is always
// on; DCHECK only in debug builds. A failed check is a bug in panoprep, so it
// throws std::logic_error (the CLI reports it as an internal error, exit 4).
#pragma once

#include <sstream>
#include <stdexcept>

namespace meshprep::detail {
[[noreturn]] inline void check_failed(const char* file, int line, const std::string& what) {
  std::ostringstream os;
  os << file << ":" << line << ": check failed: " << what;
  throw std::logic_error(os.str());
}
}  // namespace meshprep::detail

#define PANOPREP_CHECK(cond)                                                  \
  do {                                                                        \
    if (!(cond)) ::meshprep::detail::check_failed(__FILE__, __LINE__, #cond); \
  } while (0)

#define PANOPREP_CHECK_OP(a, op, b)                                              \
  do {                                                                           \
    const auto& va_ = (a);                                                       \
    const auto& vb_ = (b);                                                       \
    if (!(va_ op vb_)) {                                                         \
      std::ostringstream os_;                                                    \
      os_ << #a " " #op " " #b " with " #a " = " << va_ << ", " #b " = " << vb_; \
      ::meshprep::detail::check_failed(__FILE__, __LINE__, os_.str());           \
    }                                                                            \
  } while (0)

#define PANOPREP_CHECK_EQ(a, b) PANOPREP_CHECK_OP(a, ==, b)
#define PANOPREP_CHECK_LT(a, b) PANOPREP_CHECK_OP(a, <, b)
#define PANOPREP_CHECK_LE(a, b) PANOPREP_CHECK_OP(a, <=, b)

#ifndef NDEBUG
#define PANOPREP_DCHECK(cond) PANOPREP_CHECK(cond)
#define PANOPREP_DCHECK_MESH(mesh) (mesh).validate()
#else
#define PANOPREP_DCHECK(cond) ((void)0)
#define PANOPREP_DCHECK_MESH(mesh) ((void)0)
#endif
