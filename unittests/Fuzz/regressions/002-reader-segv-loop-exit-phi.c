/* shaderjit-fuzz regression 002: the cache reader crashes (SIGSEGV).
 * Found by shaderjit-fuzz --count 10000 --seed 100000 at seed 100141
 * (reduced by the fuzzer from 53 to 29 lines, then by hand).
 * Parameter set: p4
 * Loader values:   p0=-9.2245834152804651 p1=3 p2=6.5513300258930087
 *                  p3=-8.840545121757156 p4=2
 * Reader values 0: the same with p4=0; reader values 1: with p4=6.
 * Expected: loader then reader give the original shader's colours (the
 * original runs fine). Actual: the reader kernel crashes with SIGSEGV on the
 * first span (object 1, 64x48 G-buffer); `shaderjit verify
 * 002-reader-segv-loop-exit-phi.c -p p4` crashes the same way, also with
 * the build of commit 72aa756, so it predates the runtime-safety work.
 * In gdb the fault is in the JIT'd, AVX-512-vectorized reader loop: a
 * vpblendmq selects per lane between two addresses 8 bytes apart
 * (0x7fffffffd0b0 / 0x7fffffffd0b8, on the stack), a vpgatherqq loads a
 * "plane pointer" from them (0 there), pixel * 8 is added, and the
 * vgatherqpd through that pointer faults: LLVM has merged the loads of two
 * cache planes on the two paths into the join (`phi [%sub16.i.cached],
 * [%add.i199.cached]`, slots 1 and 7 of 13) as a load through a select of
 * plane-table addresses, and the table it indexes is not the planes array.
 * The shape matters: the loop assigning the parameter p1 (so that p1 leaves
 * the loop as a phi of a dependent value), the `p0 <= p0` (an fcmp ord),
 * and the SetPixelColor calls on both arms.
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/002-reader-segv-loop-exit-phi.c --no-isolate
 * @fuzz size 64 48
 * @fuzz set p4
 * @fuzz params p0 p1 p2 p3 p4
 * @fuzz v0 -9.2245834152804651 3 6.5513300258930087 -8.840545121757156 2
 * @fuzz v1 -9.2245834152804651 3 6.5513300258930087 -8.840545121757156 0
 * @fuzz v1 -9.2245834152804651 3 6.5513300258930087 -8.840545121757156 6
 */
#pragma shaderjit param p0 default(-9.5) range(-10, -9)
#pragma shaderjit param p1 default(3) range(1, 9)
#pragma shaderjit param p2 default(101) range(1, 101)
#pragma shaderjit param p3 default(-8.5) range(-10, -8)
#pragma shaderjit param p4 default(2) range(-4, 7)
void Fuzz100141(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p0, int p1, double p2, double p3, int p4) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  Vec object_position = trans_vector(model_inverse, world_position);
  Vec eye_vector = VecNormalize(VecSub(eye_position, world_position));
double d6 = surface_normal.x;
  int n7 = (((p4 > 8) ? j : p1)) % 1000;
  for (int k8 = 0; k8 < 2; k8 = k8 + 1) {
    p1 = n7;
  }
    SetPixelColor(j, i, VecCross(object_position, eye_position), dib);
  if (!((p0 <= p0) && !((double)p1 >= (double)n7))) {
    SetPixelColor(j, i, vec(eye_vector.z * object_position.y, p2, depth), dib);
  }
  Vec v9 = object_position;
  if ((p1 == 3)) {
    double d11 = (0.75 / (1.0 + fabs(depth)));
      SetPixelColor(j, i, vec(log(fabs(world_position.y)), p0, d11), dib);
  }
  Vec rgb = vec((double)i * 0.75 + (double)p1 * 2.125 + p3 + object_position.y * 0.875 + d6, (log(fabs(p0) + 0.5) + (6.5 * eye_position.y)), (double)p4 * 1.625 + world_position.z + eye_vector.y * 2.125 + (double)n7 + v9.z);
  if (((p0 < p2 ? depth : depth) < p3)) {
    SetPixelColor(j, i, rgb, dib);
  }
}
