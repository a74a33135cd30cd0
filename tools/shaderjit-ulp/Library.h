/*===- Library.h - The math library, compiled natively for measurement ----===*
 *
 * Library.c compiles lib/Runtime/include/shaderjit_math.h (and
 * shaderjit_trig.h where it exists) as C with contraction off and exports
 * each entry point as an ordinary function.
 *===----------------------------------------------------------------------===*/
#ifndef SHADERJIT_ULP_LIBRARY_H
#define SHADERJIT_ULP_LIBRARY_H

#ifdef __cplusplus
extern "C" {
#endif

double ulp_sj_exp(double);
double ulp_sj_log(double);
double ulp_sj_pow(double, double);

/* Trigonometric functions: defined when shaderjit_trig.h defines them
 * (CMake sets SJ_ULP_HAVE_<NAME> for each); null otherwise. */
typedef double (*ulp_fn1)(double);
typedef double (*ulp_fn2)(double, double);
extern const ulp_fn1 ulp_sj_sin, ulp_sj_cos, ulp_sj_tan, ulp_sj_asin,
    ulp_sj_acos, ulp_sj_atan;
extern const ulp_fn2 ulp_sj_atan2;

#ifdef __cplusplus
}
#endif

#endif
