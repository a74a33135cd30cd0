/*===- Library.c - The math library, compiled natively for measurement ----===*
 *
 * Compiled with -O2 -ffp-contract=off -fno-fast-math (CMakeLists.txt), so
 * that the native build rounds exactly as the shaders' build does.
 *===----------------------------------------------------------------------===*/
#define SJM_FN static inline
#include "shaderjit_trig.h"
#include "Library.h"

double ulp_sj_exp(double x) { return sj_exp(x); }
double ulp_sj_log(double x) { return sj_log(x); }
double ulp_sj_pow(double x, double y) { return sj_pow(x, y); }
double ulp_sj_sin(double x) { return sj_sin(x); }
double ulp_sj_cos(double x) { return sj_cos(x); }
double ulp_sj_tan(double x) { return sj_tan(x); }
double ulp_sj_asin(double x) { return sj_asin(x); }
double ulp_sj_acos(double x) { return sj_acos(x); }
double ulp_sj_atan(double x) { return sj_atan(x); }
double ulp_sj_atan2(double y, double x) { return sj_atan2(y, x); }
