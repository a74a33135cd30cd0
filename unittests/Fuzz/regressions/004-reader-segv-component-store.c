/* shaderjit-fuzz regression 004: the cache reader crashes (SIGSEGV).
 * Found by shaderjit-fuzz --count 10000 --seed 100000 at seed 101994
 * (reduced by the fuzzer from 52 to 33 lines, then by hand). Probably the
 * same bug as 002 and 003: here the dependent branch on p4 guards a store
 * to one component, world_position.z = p3, and world_position later joins
 * cached values on several paths.
 * Parameter set: p4 (the loader's and readers' values are the @fuzz lines:
 * p0..p7 in order; only p4 differs between them).
 * Expected: loader then reader give the original's colours. Actual: the
 * reader kernel crashes with SIGSEGV (64x48 G-buffer).
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/004-reader-segv-component-store.c --no-isolate
 * @fuzz size 64 48
 * @fuzz set p4
 * @fuzz params p0 p1 p2 p3 p4 p5 p6 p7
 * @fuzz v0 0.85344188183817848 1.6210804512114028 -2 3 -7.9460999558953587 1.640819598032891 1.5173857842854859 0.62024587927243191
 * @fuzz v1 0.85344188183817848 1.6210804512114028 -2 3 -8.3932399075467501 1.640819598032891 1.5173857842854859 0.62024587927243191
 * @fuzz v1 0.85344188183817848 1.6210804512114028 -2 3 -7.2598011668935332 1.640819598032891 1.5173857842854859 0.62024587927243191
 */
#pragma shaderjit param p0 default(1) range(0, 1)
#pragma shaderjit param p1 default(2) range(0.5, 2.5)
#pragma shaderjit param p2 default(1) range(-2, 2)
#pragma shaderjit param p3 default(3) range(-2, 6)
#pragma shaderjit param p4 default(-9) range(-10, -6)
#pragma shaderjit param p5 default(1) range(0, 2)
#pragma shaderjit param p6 default(3) range(0, 4)
#pragma shaderjit param p7 default(1) range(0, 2)
int fz_int(double x) {
  return x > -1000.0 && x < 1000.0 ? (int)x : 0;
}
void Fuzz101994(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p0, double p1, double p2, int p3, double p4, double p5, double p6, double p7) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  Vec eye_vector = eye_position;
  if (((i % 2) != 0)) {
  } else {
    if (p4 < 0.0) {
          world_position.z = (double)p3;
    }
      int k18 = 0;
      for (k18 = 0; (p6 < p2) && k18 < 2; k18++) {
      }
  }
  if (world_position.x > p7) {
    SetPixelColor(j, i, world_position, dib);
  }
  if ((p6 > p4)) {
    SetPixelColor(j, i, VecNormalize(vec((-(double)j), (p7 * depth), 0.5 + fabs(VecDot(vec((-6.25), 7.25, 6.25), surface_normal)))), dib);
  }
  int n24 = (i) % 1000;
  Vec rgb = vec(world_position.y, (double)n24, (double)i + (double)j);
  if (j < p3) {
    SetPixelColor(j, i, rgb, dib);
  }
}
