/* shaderjit-fuzz regression 001: atan2 is rejected by the front end.
 * Found by shaderjit-fuzz (seeds 2, 8, 10, ... of the first run: 7 of the
 * first 20 generated shaders called atan2).
 * docs/dialect.md and shaderjit.h list atan2 in the library, but compiling
 * any shader that calls it fails with
 *   001-atan2-rejected.c: error: internal error: the canonical shader still
 *   calls 'atan2'
 * (every other math function of the header compiles). Expected: the shader
 * compiles, and the case below passes like any other (loader then reader
 * equal to the original, bit for bit). Fixed in 4a5576d (libm functions
 * without an LLVM intrinsic are accepted); the generator uses atan2 again
 * (GeneratorOptions::UseAtan2).
 * Parameter set: p
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/001-atan2-rejected.c
 * @fuzz size 64 48
 * @fuzz set p
 * @fuzz params p
 * @fuzz v0 0.25
 * @fuzz v1 0.75
 */
#pragma shaderjit param p default(0.5) range(0, 1)

void Atan2(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p) {
  double a = atan2(surface_normal.y, surface_normal.x);
  SetPixelColor(j, i, vec(a * p, a, p), dib);
}
