void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  while (k > 0) {
    break;
  }
  SetPixelColor(j, i, vec(k, k, k), dib);
}
