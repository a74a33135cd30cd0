static double odd(int n);
static double even(int n) { return n == 0 ? 1 : odd(n - 1); }
static double odd(int n) { return n == 0 ? 0 : even(n - 1); }

void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  SetPixelColor(j, i, vec(k, k, even(4)), dib);
}
