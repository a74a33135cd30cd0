static double fact(int n) { return n < 2 ? 1 : n * fact(n - 1); }

void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  SetPixelColor(j, i, vec(k, k, fact(3)), dib);
}
