/*===- Library.c - The math library, compiled natively for measurement ----===*
 *
 * Compiled with -O2 -ffp-contract=off -fno-fast-math (CMakeLists.txt), so
 * that the native build rounds exactly as the shaders' build does.
 *===----------------------------------------------------------------------===*/
#define SJM_FN static inline
#include "shaderjit_math.h"
#include "Library.h"

double ulp_sj_exp(double x) { return sj_exp(x); }
double ulp_sj_log(double x) { return sj_log(x); }
double ulp_sj_pow(double x, double y) { return sj_pow(x, y); }

#ifdef SJ_ULP_HAVE_TRIG
#include "shaderjit_trig.h"
#endif

#define SJ_ULP_WRAP1(name, have)                                              \
  static double ulp_w_##name(double x) { return sj_##name(x); }              \
  const ulp_fn1 ulp_sj_##name = ulp_w_##name;
#define SJ_ULP_NONE(name, type) const type ulp_sj_##name = 0;

#ifdef SJ_ULP_HAVE_SIN
SJ_ULP_WRAP1(sin, 1)
#else
SJ_ULP_NONE(sin, ulp_fn1)
#endif
#ifdef SJ_ULP_HAVE_COS
SJ_ULP_WRAP1(cos, 1)
#else
SJ_ULP_NONE(cos, ulp_fn1)
#endif
#ifdef SJ_ULP_HAVE_TAN
SJ_ULP_WRAP1(tan, 1)
#else
SJ_ULP_NONE(tan, ulp_fn1)
#endif
#ifdef SJ_ULP_HAVE_ASIN
SJ_ULP_WRAP1(asin, 1)
#else
SJ_ULP_NONE(asin, ulp_fn1)
#endif
#ifdef SJ_ULP_HAVE_ACOS
SJ_ULP_WRAP1(acos, 1)
#else
SJ_ULP_NONE(acos, ulp_fn1)
#endif
#ifdef SJ_ULP_HAVE_ATAN
SJ_ULP_WRAP1(atan, 1)
#else
SJ_ULP_NONE(atan, ulp_fn1)
#endif
#ifdef SJ_ULP_HAVE_ATAN2
static double ulp_w_atan2(double y, double x) { return sj_atan2(y, x); }
const ulp_fn2 ulp_sj_atan2 = ulp_w_atan2;
#else
SJ_ULP_NONE(atan2, ulp_fn2)
#endif
