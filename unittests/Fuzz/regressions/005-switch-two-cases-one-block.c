/* shaderjit-fuzz regression 005: the cache loader does not verify, so the
 * shader is not specialized on p0 (the reader is the unspecialized shader).
 * Found by shaderjit-fuzz --count 5000 --seed 805000 at seed 805187 (the
 * set {p0} fell back with "the cache loader does not verify: PHINode
 * should have one entry for each predecessor of its parent basic block!");
 * reduced by line deletion while that message stayed, loop steps put back.
 * Cause: the loop's early return leaves a `switch` on the cleanup slot
 * that reaches if.end67 by two cases. The loader replaces the dependent
 * switch by a jump to its post-dominator, and removed only one of the two
 * phi entries of if.end67 for the switch's block (removePredecessor takes
 * one entry per call), so the phi of p4 kept a stale one. Fixed in
 * SplitShader.cpp (skipRegion: once per edge).
 * Expected: specialized and bit-exact. Before the fix: bit-exact, but
 * unspecialized; the test fails on "does not verify".
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/005-switch-two-cases-one-block.c --no-isolate
 * @fuzz size 64 48
 * @fuzz set p0
 * @fuzz params p0 p1 p2 p3 p4
 * @fuzz v0 3 0.5 4 -1.25 2.5
 * @fuzz v1 -2 0.5 4 -1.25 2.5
 * @fuzz v1 7 0.5 4 -1.25 2.5
 */
void Fuzz805187(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, int p0, double p1, int p2, double p3, double p4) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  Vec eye_vector = VecNormalize(VecSub(eye_position, world_position));
  int w4 = 0;
  do {
    w4 = w4 + 1;
  } while (w4 < 1 && w4 < p2);
  for (int k5 = 0; k5 < 4 && k5 < (i % 6); k5 = k5 + 1) {
    p2 = (((p4 >= p3) && ((p3 <= (-0.5)) || ((p2 % 2) == 0))) ? ((p3 <= (-2.25))) : p0);
  }
  if (!(atan(7.0) < VecLength(vec((-0.25), 3.5, 6.0)))) {
    p4 = atan2(VecDot(eye_vector, eye_position), step(p4, p1));
    int n8 = (((p2 - ((depth <= (double)p2) ? w4 : j)) * (((-2) * w4) - (p0 * w4)))) % 1000;
    for (int k9 = 0; k9 < 1 && k9 < p4 * 11.0; k9++) {
      int n10 = p0;
      if ((((p2 * (k9 - p2)) % 2) == 0)) {
        SetPixelColor(j, i, VecAdd(VecNeg(vec(8.0, 5.5, (-6.0))), vec((p4 / 0.375), (-p1), (p4 - p4))), dib);
        return;
      }
    }
  }
  if (!((i % 2) == 0)) {
  } else if (((depth <= 2.75) && (p3 > p4))) {
    int w13 = 0;
    while (w13 < (j % 9) && w13 < 3) {
      w13 = w13 + 1;
    }
  }
}