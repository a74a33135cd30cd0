double exp(double); double log(double); double pow(double, double);
#define N 4096
void g_exp(const double *restrict x, double *restrict o) { for (int i = 0; i < N; i++) o[i] = exp(x[i]); }
void g_log(const double *restrict x, double *restrict o) { for (int i = 0; i < N; i++) o[i] = log(x[i]); }
void g_pow(const double *restrict x, const double *restrict y, double *restrict o) { for (int i = 0; i < N; i++) o[i] = pow(x[i], y[i]); }
void g_pow_yconst(const double *restrict x, double y, double *restrict o) { for (int i = 0; i < N; i++) o[i] = pow(x[i], y); }
