void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  /* clang 17-19 loop forever on this in C (found by the front-end fuzzer) */
  double x = (::k);
  SetPixelColor(j, i, vec(x, x, x), dib);
}
