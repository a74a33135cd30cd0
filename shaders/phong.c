/* The Phong-like shader of the paper's Figure 1 (Guenter, Knoblock, Ruf,
 * "Specializing Shaders", SIGGRAPH 95), as printed apart from the evident
 * transcription fixes: the typeset "</pre>" after the second test and the
 * missing closing brace. The pragmas give each control parameter a default
 * and a slider range; any C compiler ignores them. */

#pragma shaderjit param red default(0.8) range(0, 1)
#pragma shaderjit param green default(0.3) range(0, 1)
#pragma shaderjit param blue default(0.2) range(0, 1)
#pragma shaderjit param specular default(20) range(1, 200)
#pragma shaderjit param ks default(0.5) range(0, 1)
#pragma shaderjit param kd default(0.7) range(0, 1)
#pragma shaderjit param ambient default(0.1) range(0, 1)
#pragma shaderjit param lx default(-6) range(-20, 20)
#pragma shaderjit param ly default(10) range(-20, 20)
#pragma shaderjit param lz default(8) range(-20, 20)

void Phong(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
             Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
             PImageStruct dib,
             /* the following are the control parameters for this shader */
             double red, double green, double blue, double specular,
             double ks, double kd, double ambient, double lx, double ly, double lz)
{
      Vec light = {lx, ly, lz};
       Vec world_position, light_vector, h_vector, eye_vector;
       double specular_component, diffuse_component, n_dot_h;
       Vec rgb = {red, green, blue};
       world_position = trans_vector(view_inverse, vec(i, j, depth));
       eye_vector = VecNormalize(VecSub(eye_position, world_position));
       light_vector = VecNormalize(VecSub(light, world_position));
      h_vector = VecNormalize(VecAdd(light_vector, eye_vector));
      n_dot_h = VecDot(surface_normal, h_vector);
       if (n_dot_h > 0)
             specular_component = pow(n_dot_h, specular);
       else
             specular_component = 0;
       diffuse_component = VecDot(surface_normal, light_vector);
      if (diffuse_component < 0)
             diffuse_component = 0;
       rgb = VecScalarMul(rgb,
             (kd*diffuse_component + ambient) + ks*specular_component);
       SetPixelColor(j, i, rgb, dib);
}
