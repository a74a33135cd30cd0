double g = 1.0;

void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  SetPixelColor(j, i, vec(k, g, k), dib);
}
