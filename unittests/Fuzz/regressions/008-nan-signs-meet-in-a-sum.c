/* shaderjit-fuzz regression 008: NaNs of both signs meet in one sum.
 * Found by shaderjit-fuzz (seed 4201242 of a 2,000-shader run), reduced
 * from 43 to 20 lines.
 * v13 normalizes a zero vector: 0/0 at run time, x86's default NaN, whose
 * sign bit is set; v18.z comes from fabs of a NaN, the same NaN without the
 * sign. Both reach the green channel's sum, and x86 returns the first
 * operand's NaN, which the optimizer may choose differently in the
 * original and in the reader:
 *   g: original -nan (0xfff8000000000000), loader+reader nan (0x7ff8000000000000)
 * Expected: the case passes (every NaN of the image is the canonical quiet
 * NaN, docs/specialization.md). Fixed by the kernels' canonical NaN store.
 * Parameter set: p1
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/008-nan-signs-meet-in-a-sum.c
 * @fuzz size 64 48
 * @fuzz set p1
 * @fuzz params p0 t0 p1
 * @fuzz v0 -8.4560157408296241 3 2.0799630907185271
 * @fuzz v1 -8.4560157408296241 3 5.8712196758391606
 * @fuzz v1 -8.4560157408296241 3 3.0869051686139004
 * @fuzz v1 -8.4560157408296241 3 2.4213668174039715
 */
/* shaderjit-fuzz seed 4201242 */
#pragma shaderjit param p0 default(-5) range(-10, 0)
#pragma shaderjit param p1 default(7.5) range(0, 10)
void Fuzz4201242(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p0, Texture t0, double p1) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  Vec object_position = trans_vector(model_inverse, world_position);
  double d11 = texture1(t0, depth, (depth * 26.0 + surface_st().y));
  world_position = eye_position;
  Vec v12 = texture(t0, surface_st().x, (depth * 14.0 + surface_st().y));
  Vec v13 = VecNormalize(VecSub(eye_position, world_position));
  Vec v14 = vec(5.75, p1, p1);
  double d15 = v14.z;
  int n16 = (i) % 1000;
  d15 = sqrt(fabs(((-3.75) / (1.0 + fabs((double)i)))));
  Flt d17 = p1;
  Vec v18 = VecNormalize(vec(d11, d15, 0.5 + fabs(cos(VecDot(v13, eye_position)))));
  double d19 = exp(clamp(d11, -8.0, 8.0));
  Vec rgb = vec(world_position.x * 2.875 + v12.z + d15 + d17 * 0.375, p1 + object_position.x * 3.625 + v13.z * 1.0 + v14.y + (double)n16 + v18.z, (double)j * 3.75 + d11 + d19);
  SetPixelColor(j, i, rgb, dib);
}
