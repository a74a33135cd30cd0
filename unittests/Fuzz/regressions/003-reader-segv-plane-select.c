/* shaderjit-fuzz regression 003: the cache reader crashes (SIGSEGV).
 * Found by shaderjit-fuzz --count 10000 --seed 100000 at seed 100072
 * (reduced by the fuzzer from 66 to 29 lines, then by hand). Likely the
 * same bug as 002, in a shape without loops.
 * Parameter set: p0
 * Loader values:   p0=-1.241210203313605 p1=2.206056590582822
 *                  p2=74.468740331662019 p3=21.842619624918356
 *                  p4=1.0701628218252026 p5=-1.9162700448500196 p6=-1
 *                  p7=0.51920532893381388
 * Reader values: the same with p0=-1.7903583371551639, p0=-1.8966766196538873.
 * Expected: loader then reader give the original's colours. Actual: the
 * reader kernel crashes with SIGSEGV on object 1 (64x48 G-buffer); so does
 * `shaderjit verify 003-reader-segv-plane-select.c -p p0`. The first branch
 * is never taken (i >= 0 > p0) yet decides the crash.
 * The reader (shaderjit specialize --emit-llvm) loads the speculated cache
 * value p7 + p3 (slot 0) inside the dependent `if ((double)i < p0)` and
 * slot 1 (object_position.x) before it, then joins them in a phi. In the
 * vectorized kernel the two loads become one load through a select of two
 * addresses in the kernel's local `planes` array (KernelBuilder.cpp, step
 * 3), and that array holds 0 there: its stores are gone. The plane loads
 * carry !invariant.load (SplitShader.cpp) although the same function
 * stores the array just before, which LangRef lets LLVM read as "the value
 * before the stores"; that would explain it.
 * Replay: shaderjit-fuzz --replay unittests/Fuzz/regressions/003-reader-segv-plane-select.c --no-isolate
 * @fuzz size 64 48
 * @fuzz set p0
 * @fuzz params p0 p1 p2 p3 p4 p5 p6 p7
 * @fuzz v0 -1.241210203313605 2.206056590582822 74.468740331662019 21.842619624918356 1.0701628218252026 -1.9162700448500196 -1 0.51920532893381388
 * @fuzz v1 -1.7903583371551639 2.206056590582822 74.468740331662019 21.842619624918356 1.0701628218252026 -1.9162700448500196 -1 0.51920532893381388
 * @fuzz v1 -1.8966766196538873 2.206056590582822 74.468740331662019 21.842619624918356 1.0701628218252026 -1.9162700448500196 -1 0.51920532893381388
 */
#pragma shaderjit param p0 default(-1.25) range(-2, -1)
#pragma shaderjit param p1 default(5) range(0, 10)
#pragma shaderjit param p2 default(90) range(-10, 90)
#pragma shaderjit param p3 default(25) range(0, 100)
#pragma shaderjit param p4 default(0.75) range(0.5, 1.5)
#pragma shaderjit param p5 default(-1.75) range(-2, -1)
#pragma shaderjit param p6 default(4) range(-2, 6)
#pragma shaderjit param p7 default(0.5) range(0, 2)
void Fuzz100072(int i, int j, Vec eye_position, Vec surface_normal, Flt depth, Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse, PImageStruct dib, double p0, double p1, double p2, double p3, double p4, double p5, int p6, double p7) {
  Vec world_position = trans_vector(view_inverse, vec(i, j, depth));
  Vec object_position = trans_vector(model_inverse, world_position);
  if ((double)i < p0) {
    p3 = (double)j;
    object_position = vec(p7 + p3, p3, 3.5);
  }
  if ((world_position.y > acos(clamp(step(world_position.x, depth), -1.0, 1.0)))) {
    object_position = vec(6.0, 5.0, 3.0);
  } else {
    p3 = (double)i;
  }
  Vec v10 = VecCross(object_position, surface_normal);
  Vec rgb = vec(p3, world_position.y + object_position.y, v10.y);
  SetPixelColor(j, i, rgb, dib);
}
