/* shaderjit-fuzz regression 006: a value needed after a skipped branch had
 * no definition on the skipping edge, so the shader was not specialized on
 * p2 (the reader was the unspecialized shader).
 * Found by shaderjit-fuzz --count 5000 --seed 800000 at seed 804431 (the
 * set {p2} fell back; seed 809112 {p0} had the same cause); reduced by
 * line deletion while the message stayed, loop steps put back.
 * Cause: `(p0 <= (double)p2) && ...` is a dependent branch whose arms join
 * again in a phi of w23 with one value on every entry, so the phi does not
 * depend on p2 and the loader needs it; the loader's jump from the branch
 * straight to the join had no value for it, and the split gave up. The
 * jump now carries that value (SplitShader.cpp, skipRegion).
 * Expected: specialized and bit-exact. Before the fix: bit-exact, but
 * unspecialized; the test fails on "no definition on the skipping edge".
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/006-phi-of-one-value-after-skip.c --no-isolate
 * @fuzz size 64 48
 * @fuzz set p2
 * @fuzz params p0 p1 p2
 * @fuzz v0 0.8 3 2
 * @fuzz v1 0.8 3 -1
 * @fuzz v1 0.8 3 5
 */
int fz_int(double x) {
  return x > -1000.0 && x < 1000.0 ? (int)x : 0;
}
double fzh0(double a0, double a1, double a2) {
  return (a2 - ((3.0 + 5.5) + (6.0 / (1.0 + fabs(a0)))));
}
void Fuzz804431(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p0, int p1, int p2) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  int w10 = 0;
  while (w10 < p0 && w10 < 9) {
    w10 = w10 + 1;
  }
  int w12 = 0;
  do {
    w12 = w12 + 1;
  } while (w12 < p0 * 6.5 && w12 < 9);
  if (!((fz_int(p0) % 2) == 0)) {
  }
  if ((p0 >= (p0 / 2.25))) {
  }
  int w16 = 0;
  while (w16 < p0 * 4.0 && w16 < 8) {
    w16 = w16 + 1;
  }
  int w18 = 0;
  while (w18 < VecLength(VecCross(eye_position, vec(6.75, 0.5, 1.0))) && w18 < 1) {
    if ((sin(log(fabs(0.75) + 0.5)) < ((((p1 % 2) == 0) ? p0 : 6.5) * VecDot(eye_position, world_position)))) {
    }
    w18 = w18 + 1;
  }
  Vec v22 = VecScalarMul(VecAdd(VecScalarMul(eye_position, p0), eye_position), depth);
  int w23 = 0;
  do {
    if ((((depth / (-3.25)) <= ((double)w23 + p0)) || ((p0 < 5.5) && ((p0 > depth) || (depth > 3.25))))) {
      return;
    }
    if (!((world_position.y < depth) && (w10 > p1))) {
    }
    w23 = w23 + 1;
  } while (w23 < 12);
  if (((((p0 <= (double)p2) && (p2 != w18)) && ((6 % 2) == 0)) && ((((-7.75) < (-2.0))) != (((w23 % 2) == 0) ? w12 : p1)))) {
  } else {
    p1 = w16;
  }
  double d33 = fmin((-0.75), p0);
  for (int k34 = 0; k34 < 10; k34 = k34 + 1) {
  }
  int w35 = 0;
  while (w35 < d33 * 14.5 && w35 < 12) {
    w35 = w35 + 1;
  }
  Vec rgb = vec((double)w10 + (double)w16 * 2.75 + (double)w18 + (double)w23, world_position.z + (double)w12 + v22.y, surface_normal.y * 3.125 + (double)p1 * 3.5 + d33 + (double)w35);
  SetPixelColor(j, i, rgb, dib);
}