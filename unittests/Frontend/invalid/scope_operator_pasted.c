#define JOIN(a, b) a##b
void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
           Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
           PImageStruct dib, double k)
{
  double x = (JOIN(:, :)k);
  SetPixelColor(j, i, vec(x, x, x), dib);
}
