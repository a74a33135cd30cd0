#include "shaderjit_math.h"
#define N 4096
void k_exp(const double *restrict x, double *restrict o) { for (int i = 0; i < N; i++) o[i] = sj_exp(x[i]); }
void k_log(const double *restrict x, double *restrict o) { for (int i = 0; i < N; i++) o[i] = sj_log(x[i]); }
void k_pow(const double *restrict x, const double *restrict y, double *restrict o) { for (int i = 0; i < N; i++) o[i] = sj_pow(x[i], y[i]); }
/* pow(x, specular) with specular constant for the loop */
void k_pow_yconst(const double *restrict x, double y, double *restrict o) { for (int i = 0; i < N; i++) o[i] = sj_pow(x[i], y); }
/* the x part cached (as the specializer does for pow(n_dot_h, specular) when specular varies) */
void k_pow_prep(const double *restrict x, double *restrict lh, double *restrict ll, int *restrict c) {
  for (int i = 0; i < N; i++) { sjm_pow_x p = sjm_pow_prepare(x[i]); lh[i] = p.log.hi; ll[i] = p.log.lo; c[i] = p.cls; } }
void k_pow_finish(const double *restrict lh, const double *restrict ll, const int *restrict c, double y, double *restrict o) {
  for (int i = 0; i < N; i++) { sjm_pow_x p; p.log.hi = lh[i]; p.log.lo = ll[i]; p.cls = c[i]; o[i] = sjm_pow_finish(p, y); } }
