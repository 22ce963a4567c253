#version 300 es
// A 360 frame from the six faces rendered about the viewer: pixel (i, j) of a
// W x W/2 frame looks along the contract's direction of its centre
// (latlong.h: lon = 2 pi (i + 0.5) / W - pi, lat = pi/2 - pi (j + 0.5) / H,
// d = (cos lat sin lon, sin lat, -cos lat cos lon)), and takes the nearest
// texel of the cube (no filtering: categorical views stay exact).
precision highp float;
uniform highp samplerCube uCube;
uniform vec2 uSize;  // W, H
out vec4 outColor;
void main() {
  // Row 0 of the frame is its top; gl_FragCoord counts rows from the bottom.
  vec2 ij = vec2(gl_FragCoord.x, uSize.y - gl_FragCoord.y);
  float lon = 2.0 * PI * ij.x / uSize.x - PI;
  float lat = 0.5 * PI - PI * ij.y / uSize.y;
  vec3 d = vec3(cos(lat) * sin(lon), sin(lat), -cos(lat) * cos(lon));
  outColor = texture(uCube, d);
}
