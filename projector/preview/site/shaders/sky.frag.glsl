#version 300 es
// What a ray that hits nothing shows: the global probe's image along it in
// the shaded view (as the CPU renderer), black otherwise; alpha 0 (no
// coverage).
precision highp float;
precision highp sampler2DArray;
uniform mat4 uInvViewProj;  // clip -> scene-relative world (rotation only matters)
uniform vec3 uEye;
uniform int uGlobalProbe;
uniform int uMode;
uniform mediump sampler2DArray uColor;
in vec2 vNdc;
out vec4 outColor;
void main() {
  vec4 far = uInvViewProj * vec4(vNdc, 1.0, 1.0);
  vec3 d = normalize(far.xyz / far.w - uEye);
  vec3 c = vec3(0.0);
  if (uMode == 0 && uGlobalProbe >= 0) {
    float lon = atan(d.x, -d.z), lat = atan(d.y, length(d.xz));
    float u = (lon + PI) / (2.0 * PI);
    c = textureLod(uColor, vec3(u >= 1.0 ? u - 1.0 : u, (0.5 * PI - lat) / PI, float(uGlobalProbe)), 0.0).rgb;
  }
  outColor = vec4(srgb(c), 0.0);
}
