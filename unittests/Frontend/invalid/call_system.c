int system(int command);

void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  double x = system(0);
  SetPixelColor(j, i, vec(x, k, k), dib);
}
