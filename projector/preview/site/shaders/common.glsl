// Shared by the fragment shaders (the page puts it after their #version and
// precision lines): pi and the sRGB encoding of linear colour.
const float PI = 3.14159265358979;
vec3 srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
