#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>
#define N 4096
typedef void (*f1)(const double *, double *);
typedef void (*f2)(const double *, const double *, double *);
typedef void (*fy)(const double *, double, double *);
#define K1(p) void p##_exp(const double *, double *); void p##_log(const double *, double *); void p##_pow(const double *, const double *, double *);
K1(a) K1(b) K1(c) K1(g) K1(v8) K1(v4)
void a_pow_yconst(const double *, double, double *); void b_pow_yconst(const double *, double, double *); void c_pow_yconst(const double *, double, double *); void g_pow_yconst(const double *, double, double *);
void a_pow_prep(const double *, double *, double *, int *); void a_pow_finish(const double *, const double *, const int *, double, double *);
void b_pow_prep(const double *, double *, double *, int *); void b_pow_finish(const double *, const double *, const int *, double, double *);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static double X[N], Y[N], O[N], LX[N], PX[N], PY[N], LH[N], LL[N]; static int CL[N];
static double sink;
#define REPS 200
#define TIME(expr) ({ double best = 1e9; for (int t = 0; t < 40; t++) { double t0 = now(); for (int r = 0; r < REPS; r++) { expr; sink += O[r & (N-1)]; } double dt = (now() - t0) / REPS / N * 1e9; if (dt < best) best = dt; } best; })
int main(void) {
  srand(7);
  for (int i = 0; i < N; i++) {
    double u = rand() / (RAND_MAX + 1.0), v = rand() / (RAND_MAX + 1.0);
    X[i] = -700 + 1400 * u;                 /* exp */
    LX[i] = ldexp(0.5 + 0.5 * v, (int)(u * 200) - 100); /* log */
    PX[i] = 0.001 + 0.999 * u;              /* pow: n_dot_h in (0, 1] */
    PY[i] = 1 + 199 * v;                    /* specular in [1, 200] */
  }
  printf("| kernel | sj 512-bit | sj 256-bit | sj scalar | glibc scalar | libmvec 512-bit | libmvec 256-bit |\n|---|---:|---:|---:|---:|---:|---:|\n");
  printf("| exp | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", TIME(a_exp(X, O)), TIME(b_exp(X, O)), TIME(c_exp(X, O)), TIME(g_exp(X, O)), TIME(v8_exp(X, O)), TIME(v4_exp(X, O)));
  printf("| log | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", TIME(a_log(LX, O)), TIME(b_log(LX, O)), TIME(c_log(LX, O)), TIME(g_log(LX, O)), TIME(v8_log(LX, O)), TIME(v4_log(LX, O)));
  printf("| pow | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", TIME(a_pow(PX, PY, O)), TIME(b_pow(PX, PY, O)), TIME(c_pow(PX, PY, O)), TIME(g_pow(PX, PY, O)), TIME(v8_pow(PX, PY, O)), TIME(v4_pow(PX, PY, O)));
  printf("| pow, y loop-invariant | %.2f | %.2f | %.2f | %.2f | | |\n", TIME(a_pow_yconst(PX, 20.0 + (sink > 1e300), O)), TIME(b_pow_yconst(PX, 20.0 + (sink > 1e300), O)), TIME(c_pow_yconst(PX, 20.0 + (sink > 1e300), O)), TIME(g_pow_yconst(PX, 20.0 + (sink > 1e300), O)));
  a_pow_prep(PX, LH, LL, CL);
  printf("| pow, x part cached (finish only) | %.2f | %.2f | | | | |\n", TIME(a_pow_finish(LH, LL, CL, 20.0 + (sink > 1e300), O)), TIME(b_pow_finish(LH, LL, CL, 20.0 + (sink > 1e300), O)));
  printf("| pow, x part only (prepare) | %.2f | %.2f | | | | |\n", TIME(a_pow_prep(PX, LH, LL, CL)), TIME(b_pow_prep(PX, LH, LL, CL)));
  /* The same bits from the 512-bit, the 256-bit and the scalar (x86-64
   * baseline, not vectorized) builds. */
  static double O2[N], O3[N];
  int diff = 0;
  a_pow(PX, PY, O); b_pow(PX, PY, O2); c_pow(PX, PY, O3);
  diff += memcmp(O, O2, sizeof O) != 0 || memcmp(O, O3, sizeof O) != 0;
  a_exp(X, O); b_exp(X, O2); c_exp(X, O3);
  diff += memcmp(O, O2, sizeof O) != 0 || memcmp(O, O3, sizeof O) != 0;
  a_log(LX, O); b_log(LX, O2); c_log(LX, O3);
  diff += memcmp(O, O2, sizeof O) != 0 || memcmp(O, O3, sizeof O) != 0;
  printf("\nfunctions whose 512-bit, 256-bit and scalar results differ: %d\n", diff);
  return (int)(sink * 0);
}
