#include <immintrin.h>
#define N 4096
__m512d _ZGVeN8v_exp(__m512d); __m512d _ZGVeN8v_log(__m512d); __m512d _ZGVeN8vv_pow(__m512d, __m512d);
__m256d _ZGVdN4v_exp(__m256d); __m256d _ZGVdN4v_log(__m256d); __m256d _ZGVdN4vv_pow(__m256d, __m256d);
void v8_exp(const double *x, double *o) { for (int i = 0; i < N; i += 8) _mm512_storeu_pd(o + i, _ZGVeN8v_exp(_mm512_loadu_pd(x + i))); }
void v8_log(const double *x, double *o) { for (int i = 0; i < N; i += 8) _mm512_storeu_pd(o + i, _ZGVeN8v_log(_mm512_loadu_pd(x + i))); }
void v8_pow(const double *x, const double *y, double *o) { for (int i = 0; i < N; i += 8) _mm512_storeu_pd(o + i, _ZGVeN8vv_pow(_mm512_loadu_pd(x + i), _mm512_loadu_pd(y + i))); }
void v4_exp(const double *x, double *o) { for (int i = 0; i < N; i += 4) _mm256_storeu_pd(o + i, _ZGVdN4v_exp(_mm256_loadu_pd(x + i))); }
void v4_log(const double *x, double *o) { for (int i = 0; i < N; i += 4) _mm256_storeu_pd(o + i, _ZGVdN4v_log(_mm256_loadu_pd(x + i))); }
void v4_pow(const double *x, const double *y, double *o) { for (int i = 0; i < N; i += 4) _mm256_storeu_pd(o + i, _ZGVdN4vv_pow(_mm256_loadu_pd(x + i), _mm256_loadu_pd(y + i))); }
