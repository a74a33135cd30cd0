/*===- shaderjit.h - The shader dialect's types and library ---------------===*
 *
 * Included into every shader (implicitly, and again harmlessly by an explicit
 * #include <shaderjit.h>). Its routines are compiled with the shader so that
 * they inline and specialize with it. It declares its own math prototypes:
 * parsing the system's math.h would dominate front-end time.
 *
 * Control-parameter metadata is written as a pragma, which any C compiler
 * accepts and ignores:
 *
 *   #pragma shaderjit param specular default(20) range(1, 200)
 *
 * Library routines are pure; SetPixelColor is the only side effect.
 *===----------------------------------------------------------------------===*/
#ifndef SHADERJIT_DIALECT_H
#define SHADERJIT_DIALECT_H

typedef double Flt;
typedef _Bool bool;
#define true 1
#define false 0

typedef struct Vec {
  double x, y, z;
} Vec;

/* Row-major: m[row][column], acting on column vectors. */
typedef struct Matrix {
  double m[4][4];
} Matrix;

/* The output context of the pixel being shaded. */
typedef struct ImageStruct {
  double r, g, b;
} ImageStruct;
typedef ImageStruct *PImageStruct;

#define SJ_LIB static inline __attribute__((always_inline, unused))

/* An image texture: only a control parameter's type (after the nine
 * standard ones), passed on to texture() and texture1() or to the shader's
 * own functions. A scene binds it to an image file. The handle is the
 * runtime's; shaders never read it. */
typedef struct Texture {
  double sj_handle;
} Texture;

/* The runtime's inputs behind surface_st() and texture(); shaders call those
 * instead. Pure: the same arguments give the same result. The front end
 * gives each lookup the screen-space derivatives of its coordinates. */
__attribute__((const)) double sj_surface_s(void);
__attribute__((const)) double sj_surface_t(void);
__attribute__((const)) double sj_texture_lookup(double handle, double s,
                                                double t, int channel);

/* Math: the C library's names. The exact ones (sqrt, floor, ceil, fabs,
 * fmod, fmin, fmax) compile to LLVM's intrinsics and instructions; fmin
 * and fmax order -0 below +0 (docs/dialect.md). */
double sqrt(double);
double floor(double);
double ceil(double);
double fabs(double);
double fmod(double, double);
double fmin(double, double);
double fmax(double, double);

/* The transcendental functions are shaderjit's own (shaderjit_math.h,
 * shaderjit_trig.h): the same bits in every kernel, scalar or vector, and
 * open to specialization. Being static, these are not the C library's
 * builtins: clang neither folds nor lowers them. */
#include "shaderjit_trig.h"
SJ_LIB double pow(double x, double y) { return sj_pow(x, y); }
SJ_LIB double exp(double x) { return sj_exp(x); }
SJ_LIB double log(double x) { return sj_log(x); }
SJ_LIB double sin(double x) { return sj_sin(x); }
SJ_LIB double cos(double x) { return sj_cos(x); }
SJ_LIB double tan(double x) { return sj_tan(x); }
SJ_LIB double asin(double x) { return sj_asin(x); }
SJ_LIB double acos(double x) { return sj_acos(x); }
SJ_LIB double atan(double x) { return sj_atan(x); }
SJ_LIB double atan2(double y, double x) { return sj_atan2(y, x); }

/* Vectors (the paper's names, then the rest). */
SJ_LIB Vec vec(double x, double y, double z) {
  Vec v = {x, y, z};
  return v;
}
SJ_LIB Vec VecAdd(Vec a, Vec b) { return vec(a.x + b.x, a.y + b.y, a.z + b.z); }
SJ_LIB Vec VecSub(Vec a, Vec b) { return vec(a.x - b.x, a.y - b.y, a.z - b.z); }
SJ_LIB Vec VecMul(Vec a, Vec b) { return vec(a.x * b.x, a.y * b.y, a.z * b.z); }
SJ_LIB Vec VecScalarMul(Vec a, double s) { return vec(a.x * s, a.y * s, a.z * s); }
SJ_LIB Vec VecNeg(Vec a) { return vec(-a.x, -a.y, -a.z); }
SJ_LIB double VecDot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
SJ_LIB double VecLength(Vec a) { return sqrt(VecDot(a, a)); }
SJ_LIB Vec VecCross(Vec a, Vec b) {
  return vec(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
             a.x * b.y - a.y * b.x);
}
SJ_LIB Vec VecNormalize(Vec a) {
  double len = VecLength(a);
  return vec(a.x / len, a.y / len, a.z / len);
}

/* M * (p, 1) followed by the homogeneous divide. */
SJ_LIB Vec trans_vector(Matrix m, Vec p) {
  double x = m.m[0][0] * p.x + m.m[0][1] * p.y + m.m[0][2] * p.z + m.m[0][3];
  double y = m.m[1][0] * p.x + m.m[1][1] * p.y + m.m[1][2] * p.z + m.m[1][3];
  double z = m.m[2][0] * p.x + m.m[2][1] * p.y + m.m[2][2] * p.z + m.m[2][3];
  double w = m.m[3][0] * p.x + m.m[3][1] * p.y + m.m[3][2] * p.z + m.m[3][3];
  return vec(x / w, y / w, z / w);
}

/* Scalar helpers, as in shading languages. */
SJ_LIB double clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}
SJ_LIB double mix(double a, double b, double t) { return a + (b - a) * t; }
SJ_LIB double step(double edge, double x) { return x < edge ? 0.0 : 1.0; }
SJ_LIB double smoothstep(double e0, double e1, double x) {
  double t = clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/* Perlin's improved solid noise (2002): deterministic, in [-1, 1]. */
static const int sj_perm[512] = {
#define SJ_PERM                                                                \
  151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140,  \
      36, 103, 30, 69, 142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, \
      234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32, 57, 177,    \
      33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, \
      71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60,     \
      211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, \
      25, 63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200,   \
      196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186, 3, 64,   \
      52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85,     \
      212, 207, 206, 59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, \
      213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43,    \
      172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, \
      112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191,  \
      179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31,    \
      181, 199, 106, 157, 184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150,    \
      254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141, 128, 195,    \
      78, 66, 215, 61, 156, 180
    SJ_PERM, SJ_PERM
#undef SJ_PERM
};

SJ_LIB double sj_fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}
SJ_LIB double sj_lerp(double t, double a, double b) { return a + t * (b - a); }
SJ_LIB double sj_grad(int hash, double x, double y, double z) {
  /* Perlin's gradient: u + v with u in {x, y}, v in {y, x, z}, each negated
   * by a bit of the hash. Chosen and negated on the bits, with integer masks:
   * a select of doubles is a branch in scalar x86 code (mispredicted half
   * the time on a hash), and h == 12 || h == 14 would become a switch, which
   * stops the loop vectorizer ((h | 2) == 14 is the same test). The values
   * are those of the plain form: a negation flips the sign bit. */
  int h = hash & 15;
  sjm_u64 bx = sjm_bits(x), by = sjm_bits(y), bz = sjm_bits(z);
  sjm_u64 take_x = 0 - (sjm_u64)(h < 8);
  sjm_u64 take_y = 0 - (sjm_u64)(h < 4);
  sjm_u64 take_xz = 0 - (sjm_u64)((h | 2) == 14);
  sjm_u64 bu = (bx & take_x) | (by & ~take_x);
  sjm_u64 bxz = (bx & take_xz) | (bz & ~take_xz);
  sjm_u64 bv = (by & take_y) | (bxz & ~take_y);
  double u = sjm_double(bu ^ ((sjm_u64)(h & 1) << 63));
  double v = sjm_double(bv ^ ((sjm_u64)((h >> 1) & 1) << 63));
  return u + v;
}

/* Lattice coordinate modulo 256, wrapped in double so that huge, infinite or
 * NaN coordinates never reach an undefined int conversion. */
SJ_LIB int sj_wrap(double f) {
  double w = f - 256.0 * floor(f / 256.0);
  return w >= 0.0 && w < 256.0 ? (int)w : 0;
}

SJ_LIB double noise(Vec p) {
  double fx = floor(p.x), fy = floor(p.y), fz = floor(p.z);
  int X = sj_wrap(fx), Y = sj_wrap(fy), Z = sj_wrap(fz);
  double x = p.x - fx, y = p.y - fy, z = p.z - fz;
  double u = sj_fade(x), v = sj_fade(y), w = sj_fade(z);
  int A = sj_perm[X] + Y, AA = sj_perm[A] + Z, AB = sj_perm[A + 1] + Z;
  int B = sj_perm[X + 1] + Y, BA = sj_perm[B] + Z, BB = sj_perm[B + 1] + Z;
  return sj_lerp(
      w,
      sj_lerp(v,
              sj_lerp(u, sj_grad(sj_perm[AA], x, y, z),
                      sj_grad(sj_perm[BA], x - 1, y, z)),
              sj_lerp(u, sj_grad(sj_perm[AB], x, y - 1, z),
                      sj_grad(sj_perm[BB], x - 1, y - 1, z))),
      sj_lerp(v,
              sj_lerp(u, sj_grad(sj_perm[AA + 1], x, y, z - 1),
                      sj_grad(sj_perm[BA + 1], x - 1, y, z - 1)),
              sj_lerp(u, sj_grad(sj_perm[AB + 1], x, y - 1, z - 1),
                      sj_grad(sj_perm[BB + 1], x - 1, y - 1, z - 1))));
}

/* The pixel's surface coordinates (docs/gbuffer.md): s in .x, t in .y, 0 in
 * .z. */
SJ_LIB Vec surface_st(void) { return vec(sj_surface_s(), sj_surface_t(), 0.0); }

/* The filtered RGB of tex at (s, t): (0, 0) is the image's top-left corner,
 * (1, 1) its bottom-right, and the image repeats outside. An unbound Texture
 * reads as black. */
SJ_LIB Vec texture(Texture tex, double s, double t) {
  return vec(sj_texture_lookup(tex.sj_handle, s, t, 0),
             sj_texture_lookup(tex.sj_handle, s, t, 1),
             sj_texture_lookup(tex.sj_handle, s, t, 2));
}
/* The first channel of tex at (s, t): a grey image's value. */
SJ_LIB double texture1(Texture tex, double s, double t) {
  return sj_texture_lookup(tex.sj_handle, s, t, 0);
}

/* Writes the colour of the pixel being shaded; x and y are accepted for the
 * paper's signature and ignored. */
SJ_LIB void SetPixelColor(int x, int y, Vec rgb, PImageStruct dib) {
  (void)x;
  (void)y;
  dib->r = rgb.x;
  dib->g = rgb.y;
  dib->b = rgb.z;
}

#undef SJ_LIB
#endif /* SHADERJIT_DIALECT_H */
