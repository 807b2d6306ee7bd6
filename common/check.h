// PF_CHECK and friends: assertions for programming errors (bugs), not for bad input.
// Bad input raises one of the exceptions in error.h instead. A failed check prints
// both operands and the location, then aborts.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace pf::detail {
[[noreturn]] inline void checkFailed(const char* file, int line, const std::string& what) {
    std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what.c_str());
    std::fflush(stderr);
    std::abort();
}
template <typename A, typename B>
std::string describe(const char* expr, const A& a, const B& b) {
    std::ostringstream s;
    s << expr << " (" << a << " vs " << b << ")";
    return s.str();
}
}  // namespace pf::detail

#define PF_CHECK(cond)                                                  \
    do {                                                                \
        if (!(cond)) ::pf::detail::checkFailed(__FILE__, __LINE__, #cond); \
    } while (0)

#define PF_CHECK_OP(a, b, op)                                                       \
    do {                                                                            \
        const auto& pfA_ = (a);                                                     \
        const auto& pfB_ = (b);                                                     \
        if (!(pfA_ op pfB_))                                                        \
            ::pf::detail::checkFailed(__FILE__, __LINE__,                           \
                                      ::pf::detail::describe(#a " " #op " " #b, pfA_, pfB_)); \
    } while (0)

#define PF_CHECK_EQ(a, b) PF_CHECK_OP(a, b, ==)
#define PF_CHECK_NE(a, b) PF_CHECK_OP(a, b, !=)
#define PF_CHECK_LT(a, b) PF_CHECK_OP(a, b, <)
#define PF_CHECK_LE(a, b) PF_CHECK_OP(a, b, <=)

#ifdef NDEBUG
#define PF_DCHECK(cond) \
    do {                \
    } while (0)
#else
#define PF_DCHECK(cond) PF_CHECK(cond)
#endif
