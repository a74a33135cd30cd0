void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  double s;
  if (k > 0)
    s = 1;
  SetPixelColor(j, i, vec(s, s, s), dib);
}
