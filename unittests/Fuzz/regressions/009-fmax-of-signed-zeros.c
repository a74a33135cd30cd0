/* shaderjit-fuzz regression 009: fmax of two zeros of opposite signs.
 * Found by shaderjit-fuzz (seed 5100239 of a 2,000-shader run), reduced
 * from 59 to 19 lines.
 * With p0 = -1 and i = 0, p0 * i is -0 and step(j, depth) is +0. LLVM's
 * maxnum may return either operand when they compare equal, and x86's
 * maximum returns its second, which the original and the reader ordered
 * differently:
 *   r: original 0 (0x0000000000000000), loader+reader -0 (0x8000000000000000)
 * Expected: the case passes. Fixed by canonicalization's fmin and fmax,
 * which order -0 below +0 whatever the operands' order (docs/dialect.md).
 * Parameter set: p0
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/009-fmax-of-signed-zeros.c
 * @fuzz size 64 48
 * @fuzz set p0
 * @fuzz params p0 p1 p2
 * @fuzz v0 0.37118327954063646 -10 2.6171924802979016
 * @fuzz v1 9 -10 2.6171924802979016
 * @fuzz v1 -1 -10 2.6171924802979016
 * @fuzz v1 3.2327925082676829 -10 2.6171924802979016
 */
/* shaderjit-fuzz seed 5100239 */
#pragma shaderjit param p0 default(6.5) range(-1, 9)
#pragma shaderjit param p1 default(-10) range(-10, 0)
#pragma shaderjit param p2 default(3) range(1, 3)
Vec fzh1(int a2) {
  double d4 = VecLength(vec(0.0, 0.25, (-3.25)));
  return vec(3.5, d4, (-1.0));
}
void Fuzz5100239(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p0, double p1, double p2) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  Vec object_position = trans_vector(model_inverse, world_position);
  if (((p1 >= p0) || (object_position.x >= (-1.5)))) {
    SetPixelColor(j, i, vec(fmax((p0 * (double)i), step((double)j, depth)), atan(sqrt(fabs(p0))), noise(fzh1((i) % 1000))), dib);
    return;
  }
  int k9 = 0;
  for (k9 = 0; k9 < p0 * 7.5 && k9 < 6; k9 = k9 + 1) {
  }
}
