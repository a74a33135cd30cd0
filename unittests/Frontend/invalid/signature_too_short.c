void Shade(int i, int j, Vec eye_position, Vec surface_normal, Flt depth)
{
}
