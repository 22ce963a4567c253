#version 300 es
// The mesh, drawn flat: each triangle's three vertices carry its geometric
// normal (as the CPU renderer's rays see it), positions are scene-relative.
precision highp float;
uniform mat4 uViewProj;  // scene-relative world -> clip
in vec3 aPos;
in vec3 aNormal;
in vec4 aColor;
out vec3 vPos;
flat out vec3 vNormal;
out vec4 vColor;
void main() {
  vPos = aPos;
  vNormal = aNormal;
  vColor = aColor;
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
