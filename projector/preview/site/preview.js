// panoprep preview: the multiprobe projection in WebGL2, walkable, with a
// deterministic capture mode for tests (docs/preview.md). No dependencies:
// the site is static and works from any local server.
'use strict';

const MODES = ['shaded', 'probe-index', 'visible-count', 'incidence', 'uv', 'fallback', 'probe-coverage'];
const EYE_HEIGHT = 1.6;

// ---------------------------------------------------------------- loading
async function fetchOk(url, as) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(url + ': ' + r.status);
  return as === 'json' ? r.json() : as === 'text' ? r.text() : r.arrayBuffer();
}

// The glb panoprep writes: float32 POSITION and COLOR_0 (VEC4), uint32 or
// uint16 indices, triangle primitives, an optional root translation.
function parseGlb(buf) {
  const dv = new DataView(buf);
  if (dv.getUint32(0, true) !== 0x46546c67) throw new Error('not a glb');
  const jsonLen = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 20, jsonLen)));
  const binStart = 20 + jsonLen + 8;
  const view = (a) => {
    const acc = json.accessors[a];
    const bv = json.bufferViews[acc.bufferView];
    const off = binStart + (bv.byteOffset || 0) + (acc.byteOffset || 0);
    const comps = {SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4}[acc.type];
    const T = {5126: Float32Array, 5125: Uint32Array, 5123: Uint16Array, 5121: Uint8Array}[acc.componentType];
    return {data: new T(buf.slice(off, off + acc.count * comps * T.BYTES_PER_ELEMENT)), comps};
  };
  const t = (json.nodes && json.nodes[0] && json.nodes[0].translation) || [0, 0, 0];
  const tris = [];
  let pos = null, col = null;
  for (const m of json.meshes) for (const p of m.primitives) {
    if ((p.mode ?? 4) !== 4) continue;
    pos = view(p.attributes.POSITION);
    if (p.attributes.COLOR_0 !== undefined) col = view(p.attributes.COLOR_0);
    tris.push(view(p.indices).data);
  }
  return {pos: pos.data, col, tris, translation: t};
}

// Flat triangles, scene-relative: each vertex carries its face's geometric
// normal (computed in double, as the CPU renderer's).
function flatten(glb, origin) {
  const n = glb.tris.reduce((s, t) => s + t.length, 0);
  const P = new Float32Array(n * 3), N = new Float32Array(n * 3), C = new Float32Array(n * 4);
  const p = glb.pos, c = glb.col;
  let o = 0;
  const at = (i) => [p[3 * i] + glb.translation[0] - origin[0], p[3 * i + 1] + glb.translation[1] - origin[1],
                     p[3 * i + 2] + glb.translation[2] - origin[2]];
  for (const idx of glb.tris) for (let f = 0; f + 2 < idx.length; f += 3) {
    const a = at(idx[f]), b = at(idx[f + 1]), d = at(idx[f + 2]);
    const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], v = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
    const nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2], nz = u[0] * v[1] - u[1] * v[0];
    const l = Math.hypot(nx, ny, nz) || 1;
    [a, b, d].forEach((q, k) => {
      P.set(q, o * 3);
      N.set([nx / l, ny / l, nz / l], o * 3);
      const vi = idx[f + k];
      if (c) for (let j = 0; j < 4; ++j) C[o * 4 + j] = j < c.comps ? c.data[vi * c.comps + j] : 1;
      else C.fill(1, o * 4, o * 4 + 4);
      ++o;
    });
  }
  return {P, N, C, count: n, hasColors: !!c};
}

// ---------------------------------------------------------------- GL
// `defines` go after the #version line of both; `common` (shaders/common.glsl)
// after the fragment shader's precision lines.
function compile(gl, vs, fs, common, defines) {
  const prog = gl.createProgram();
  const fragment = fs.replace(/((?:precision [^\n]*\n)+)/, '$1' + common);
  for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fragment]]) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src.replace('#version 300 es\n', '#version 300 es\n' + (defines || '')));
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    gl.attachShader(prog, s);
  }
  gl.linkProgram(prog);
  if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
  const u = {};
  const count = gl.getProgramParameter(prog, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < count; ++i) {
    const name = gl.getActiveUniform(prog, i).name.replace('[0]', '');
    u[name] = gl.getUniformLocation(prog, name);
  }
  return {prog, u};
}

function meshVao(gl, prog, m) {
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  for (const [name, data, size] of [['aPos', m.P, 3], ['aNormal', m.N, 3], ['aColor', m.C, 4]]) {
    const loc = gl.getAttribLocation(prog, name);
    if (loc < 0) continue;
    const b = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, b);
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(loc);
    gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
  }
  gl.bindVertexArray(null);
  return {vao, count: m.count, hasColors: m.hasColors};
}

// 4x4 column-major matrices.
const mat = {
  perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
    return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0];
  },
  lookDir(eye, fwd, up) {
    const norm = (v) => { const l = Math.hypot(...v); return v.map((x) => x / l); };
    const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const f = norm(fwd), s = norm(cross(f, up)), u = cross(s, f);
    const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return [s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0, -dot(s, eye), -dot(u, eye), dot(f, eye), 1];
  },
  mul(a, b) {
    const o = new Array(16).fill(0);
    for (let c = 0; c < 4; ++c) for (let r = 0; r < 4; ++r) for (let k = 0; k < 4; ++k) o[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
    return o;
  },
  invert(m) {  // general 4x4 inverse (cofactors)
    const inv = new Array(16), a = m;
    inv[0] = a[5]*a[10]*a[15]-a[5]*a[11]*a[14]-a[9]*a[6]*a[15]+a[9]*a[7]*a[14]+a[13]*a[6]*a[11]-a[13]*a[7]*a[10];
    inv[4] = -a[4]*a[10]*a[15]+a[4]*a[11]*a[14]+a[8]*a[6]*a[15]-a[8]*a[7]*a[14]-a[12]*a[6]*a[11]+a[12]*a[7]*a[10];
    inv[8] = a[4]*a[9]*a[15]-a[4]*a[11]*a[13]-a[8]*a[5]*a[15]+a[8]*a[7]*a[13]+a[12]*a[5]*a[11]-a[12]*a[7]*a[9];
    inv[12] = -a[4]*a[9]*a[14]+a[4]*a[10]*a[13]+a[8]*a[5]*a[14]-a[8]*a[6]*a[13]-a[12]*a[5]*a[10]+a[12]*a[6]*a[9];
    inv[1] = -a[1]*a[10]*a[15]+a[1]*a[11]*a[14]+a[9]*a[2]*a[15]-a[9]*a[3]*a[14]-a[13]*a[2]*a[11]+a[13]*a[3]*a[10];
    inv[5] = a[0]*a[10]*a[15]-a[0]*a[11]*a[14]-a[8]*a[2]*a[15]+a[8]*a[3]*a[14]+a[12]*a[2]*a[11]-a[12]*a[3]*a[10];
    inv[9] = -a[0]*a[9]*a[15]+a[0]*a[11]*a[13]+a[8]*a[1]*a[15]-a[8]*a[3]*a[13]-a[12]*a[1]*a[11]+a[12]*a[3]*a[9];
    inv[13] = a[0]*a[9]*a[14]-a[0]*a[10]*a[13]-a[8]*a[1]*a[14]+a[8]*a[2]*a[13]+a[12]*a[1]*a[10]-a[12]*a[2]*a[9];
    inv[2] = a[1]*a[6]*a[15]-a[1]*a[7]*a[14]-a[5]*a[2]*a[15]+a[5]*a[3]*a[14]+a[13]*a[2]*a[7]-a[13]*a[3]*a[6];
    inv[6] = -a[0]*a[6]*a[15]+a[0]*a[7]*a[14]+a[4]*a[2]*a[15]-a[4]*a[3]*a[14]-a[12]*a[2]*a[7]+a[12]*a[3]*a[6];
    inv[10] = a[0]*a[5]*a[15]-a[0]*a[7]*a[13]-a[4]*a[1]*a[15]+a[4]*a[3]*a[13]+a[12]*a[1]*a[7]-a[12]*a[3]*a[5];
    inv[14] = -a[0]*a[5]*a[14]+a[0]*a[6]*a[13]+a[4]*a[1]*a[14]-a[4]*a[2]*a[13]-a[12]*a[1]*a[6]+a[12]*a[2]*a[5];
    inv[3] = -a[1]*a[6]*a[11]+a[1]*a[7]*a[10]+a[5]*a[2]*a[11]-a[5]*a[3]*a[10]-a[9]*a[2]*a[7]+a[9]*a[3]*a[6];
    inv[7] = a[0]*a[6]*a[11]-a[0]*a[7]*a[10]-a[4]*a[2]*a[11]+a[4]*a[3]*a[10]+a[8]*a[2]*a[7]-a[8]*a[3]*a[6];
    inv[11] = -a[0]*a[5]*a[11]+a[0]*a[7]*a[9]+a[4]*a[1]*a[11]-a[4]*a[3]*a[9]-a[8]*a[1]*a[7]+a[8]*a[3]*a[5];
    inv[15] = a[0]*a[5]*a[10]-a[0]*a[6]*a[9]-a[4]*a[1]*a[10]+a[4]*a[2]*a[9]+a[8]*a[1]*a[6]-a[8]*a[2]*a[5];
    const det = a[0] * inv[0] + a[1] * inv[4] + a[2] * inv[8] + a[3] * inv[12];
    return inv.map((x) => x / det);
  },
};

// ---------------------------------------------------------------- the scene
class Preview {
  constructor(gl, site, sources, meshes, colors, depths, scenes) {
    this.gl = gl;
    this.site = site;
    const np = site.probes.length;
    const maxUniforms = gl.getParameter(gl.MAX_FRAGMENT_UNIFORM_VECTORS);
    // Per probe: position, weight, two volume indices (about 4 vectors with the arrays' padding).
    this.maxProbes = Math.max(np, Math.min(64, Math.floor((maxUniforms - 64) / 8)));
    const defines = '#define MAX_PROBES ' + this.maxProbes + '\n#define MAX_VOLUMES ' +
                    Math.max(1, site.probes.reduce((s, p) => s + p.volumes.length, 0)) + '\n';
    this.main = compile(gl, sources.meshVert, sources.multiprobe, sources.common, defines);
    this.sky = compile(gl, sources.fullscreenVert, sources.sky, sources.common);
    this.equirect = compile(gl, sources.fullscreenVert, sources.equirect, sources.common);
    this.meshes = {};
    for (const [k, m] of Object.entries(meshes)) this.meshes[k] = meshVao(gl, this.main.prog, m);
    this.meshName = 'simple';
    this.emptyVao = gl.createVertexArray();
    this.upload(colors, depths, scenes);
    this.mode = 0;
    this.selected = 0;
    this.blend = 1;
  }

  upload(colors, depths, scenes) {
    const gl = this.gl, s = this.site;
    const np = s.probes.length;
    this.colorTex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.colorTex);
    const w = s.color.width, h = s.color.height;
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, Math.floor(Math.log2(Math.max(w, h))) + 1, gl.SRGB8_ALPHA8, w, h, np);
    const c2 = document.createElement('canvas');
    c2.width = w, c2.height = h;
    const ctx = c2.getContext('2d', {willReadFrequently: true});
    colors.forEach((img, k) => {
      ctx.clearRect(0, 0, w, h);
      ctx.drawImage(img, 0, 0);
      gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, k, w, h, 1, gl.RGBA, gl.UNSIGNED_BYTE, ctx.getImageData(0, 0, w, h).data);
    });
    gl.generateMipmap(gl.TEXTURE_2D_ARRAY);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, gl.REPEAT);  // the seam
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    this.depthTex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.depthTex);
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.R32F, s.depth.width, s.depth.height, np);
    depths.forEach((d, k) => gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, k, s.depth.width, s.depth.height, 1, gl.RED,
                                               gl.FLOAT, d));
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    // The images' scene depth (one texel of -1 stands for none when no probe has any).
    this.sceneTex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.sceneTex);
    const sw = scenes ? s.depth.width : 1, sh = scenes ? s.depth.height : 1;
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.R32F, sw, sh, scenes ? np : 1);
    if (scenes)
      scenes.forEach((d, k) => gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, k, sw, sh, 1, gl.RED, gl.FLOAT, d));
    else
      gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, 0, 1, 1, 1, gl.RED, gl.FLOAT, new Float32Array([-1]));
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  }

  // The uniforms every view shares (probes, scores, bias, textures).
  setScene(u, eye) {
    const gl = this.gl, s = this.site;
    const np = s.probes.length;
    gl.uniform1i(u.uProbeCount, np);
    gl.uniform3fv(u.uProbePos, s.probes.flatMap((p) => this.rel(p.position)));
    gl.uniform1fv(u.uProbeLogWeight, s.probes.map((p) => Math.log(Math.max(p.weight, 1e-6))));
    let start = 0;
    const vmin = [], vmax = [], vw = [], starts = [], counts = [];
    for (const p of s.probes) {
      starts.push(start), counts.push(p.volumes.length);
      for (const v of p.volumes) vmin.push(...this.rel(v.min)), vmax.push(...this.rel(v.max)), vw.push(v.weight), ++start;
    }
    gl.uniform1iv(u.uProbeVolumeStart, starts);
    gl.uniform1iv(u.uProbeVolumeCount, counts);
    if (vw.length) {
      gl.uniform3fv(u.uVolumeMin, vmin);
      gl.uniform3fv(u.uVolumeMax, vmax);
      gl.uniform1fv(u.uVolumeWeight, vw);
    }
    gl.uniform1f(u.uOutsideVolume, s.score.outside_volume);
    gl.uniform4f(u.uScore, s.score.resolution, s.score.closer, s.score.angle, s.score.incidence);
    gl.uniform4f(u.uBias, s.bias.distance, s.bias.slope, s.bias.relative, s.bias.max_slope_tan);
    gl.uniform1fv(u.uRelError, s.probes.map((p) => p.relative_error));
    gl.uniform1fv(u.uRelErrorOverD, s.probes.map((p) => p.relative_error_over_distance));
    gl.uniform1i(u.uDepthKind, s.depth.kind === 'cubemap' ? 1 : 0);
    gl.uniform1i(u.uDepthWidth, s.depth.width);
    gl.uniform1i(u.uDepthHeight, s.depth.height);
    gl.uniform1i(u.uDepthRes, s.depth.res);
    gl.uniform1f(u.uColorHeight, s.color.height);
    gl.uniform1f(u.uExactAngle, 0.5 * Math.PI / Math.max(s.color.height, 1));
    gl.uniform1i(u.uGlobalProbe, s.global_probe);
    gl.uniform1i(u.uHasVertexColors, this.meshes[this.meshName].hasColors ? 1 : 0);
    gl.uniform3fv(u.uFallbackColor, s.fallback_color || [0, 0, 0]);
    gl.uniform3fv(u.uEye, eye);
    gl.uniform1i(u.uMode, this.mode);
    gl.uniform1i(u.uBlend, this.blend);
    const a = s.agreement || {agree: 0, detail: 0};
    gl.uniform2f(u.uAgreement, a.agree, a.detail);
    gl.uniform1i(u.uSelectedProbe, this.selected);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.depthTex);
    gl.uniform1i(u.uDepth, 0);
    gl.activeTexture(gl.TEXTURE1);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.colorTex);
    gl.uniform1i(u.uColor, 1);
    gl.activeTexture(gl.TEXTURE2);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.sceneTex);
    gl.uniform1i(u.uSceneDepth, 2);
    const other = s.other_surface || {cost: 0, tolerance: 0};
    gl.uniform1i(u.uHasSceneDepth, s.scene_depth ? 1 : 0);
    gl.uniform2f(u.uOtherSurface, other.cost, other.tolerance);
  }

  // One view into the bound framebuffer: the sky, then the mesh.
  draw(viewProj, eye, pixelAngle, equirectWidth) {
    const gl = this.gl;
    gl.clearColor(0, 0, 0, 0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.disable(gl.DEPTH_TEST);
    gl.useProgram(this.sky.prog);
    const su = this.sky.u;
    gl.uniformMatrix4fv(su.uInvViewProj, false, mat.invert(viewProj));
    gl.uniform3fv(su.uEye, eye);
    gl.uniform1i(su.uGlobalProbe, this.site.global_probe);
    gl.uniform1i(su.uMode, this.mode);
    gl.activeTexture(gl.TEXTURE1);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.colorTex);
    gl.uniform1i(su.uColor, 1);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.main.prog);
    const u = this.main.u;
    this.setScene(u, eye);
    gl.uniformMatrix4fv(u.uViewProj, false, viewProj);
    gl.uniform1f(u.uPixelAngle, pixelAngle);
    gl.uniform1f(u.uEquirectWidth, equirectWidth || 0);
    const m = this.meshes[this.meshName];
    gl.bindVertexArray(m.vao);
    gl.drawArrays(gl.TRIANGLES, 0, m.count);
    gl.bindVertexArray(null);
  }

  near() { return Math.max(1e-3, 1e-4 * this.site.diagonal); }
  far() { return 4 * this.site.diagonal + 10; }

  // A pinhole view (yaw 0 looks down -Z, +90 down +X; pitch up), as `render --camera pinhole`.
  pinhole(eye, yawDeg, pitchDeg, vfovDeg, w, h) {
    const yaw = yawDeg * Math.PI / 180, pitch = pitchDeg * Math.PI / 180;
    const fwd = [Math.sin(yaw) * Math.cos(pitch), Math.sin(pitch), -Math.cos(yaw) * Math.cos(pitch)];
    const vp = mat.mul(mat.perspective(vfovDeg * Math.PI / 180, w / h, this.near(), this.far()), mat.lookDir(eye, fwd, [0, 1, 0]));
    const pixelAngle = 2 * Math.tan(vfovDeg * Math.PI / 360) / h;
    this.gl.viewport(0, 0, w, h);
    this.draw(vp, eye, pixelAngle, 0);
  }

  // A 360 frame W x W/2 into the bound framebuffer: six faces about the
  // viewer, then the contract's equirect directions, nearest texel.
  equirectFrame(eye, width) {
    const gl = this.gl, face = Math.max(16, Math.ceil(width / 2));
    if (!this.cube || this.cube.face !== face) {
      const tex = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex);
      gl.texStorage2D(gl.TEXTURE_CUBE_MAP, 1, gl.RGBA8, face, face);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      const depth = gl.createRenderbuffer();
      gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
      gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT32F, face, face);
      this.cube = {tex, depth, fb: gl.createFramebuffer(), face};
    }
    const outer = gl.getParameter(gl.FRAMEBUFFER_BINDING);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.cube.fb);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, this.cube.depth);
    // OpenGL's cube faces seen from inside: +X -X +Y -Y +Z -Z with their up vectors.
    const dirs = [[[1, 0, 0], [0, -1, 0]], [[-1, 0, 0], [0, -1, 0]], [[0, 1, 0], [0, 0, 1]],
                  [[0, -1, 0], [0, 0, -1]], [[0, 0, 1], [0, -1, 0]], [[0, 0, -1], [0, -1, 0]]];
    const proj = mat.perspective(Math.PI / 2, 1, this.near(), this.far());
    gl.viewport(0, 0, face, face);
    dirs.forEach(([f, up], i) => {
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + i, this.cube.tex, 0);
      this.draw(mat.mul(proj, mat.lookDir(eye, f, up)), eye, 0, width);
    });
    gl.bindFramebuffer(gl.FRAMEBUFFER, outer);
    gl.viewport(0, 0, width, width / 2);
    gl.disable(gl.DEPTH_TEST);
    gl.useProgram(this.equirect.prog);
    gl.activeTexture(gl.TEXTURE2);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.cube.tex);
    gl.uniform1i(this.equirect.u.uCube, 2);
    gl.uniform2f(this.equirect.u.uSize, width, width / 2);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }

  rel(p) { return [p[0] - this.site.origin[0], p[1] - this.site.origin[1], p[2] - this.site.origin[2]]; }
}

async function load(base) {
  const site = await fetchOk(base + 'site.json', 'json');
  const names = {meshVert: 'mesh.vert.glsl', fullscreenVert: 'fullscreen.vert.glsl', multiprobe: 'multiprobe.frag.glsl',
                 sky: 'sky.frag.glsl', equirect: 'equirect.frag.glsl', common: 'common.glsl'};
  const sources = {};
  for (const [k, f] of Object.entries(names)) sources[k] = await fetchOk(base + 'shaders/' + f, 'text');
  const meshes = {simple: flatten(parseGlb(await fetchOk(base + site.mesh)), site.origin)};
  if (site.dense) meshes.dense = flatten(parseGlb(await fetchOk(base + site.dense)), site.origin);
  const colors = await Promise.all(site.probes.map((p) => new Promise((res, rej) => {
    const img = new Image();
    img.onload = () => res(img);
    img.onerror = () => rej(new Error(p.color + ' did not load'));
    img.src = base + p.color;
  })));
  const depths = await Promise.all(site.probes.map(async (p) => new Float32Array(await fetchOk(base + p.depth))));
  // Scene depth (the images' own; -1 where a probe has none), on the depth maps' grid.
  const scenes = site.scene_depth ?
      await Promise.all(site.probes.map(async (p) => new Float32Array(await fetchOk(base + p.scene_depth)))) : null;
  return {site, sources, meshes, colors, depths, scenes};
}

// ---------------------------------------------------------------- capture mode
function parseVec(s) { return s.split(',').map(Number); }

async function capture(q, data) {
  const canvas = document.getElementById('capture');
  const equirect = q.get('capture') === 'equirect';
  const width = Number(q.get('width') || 1024);
  const height = equirect ? width / 2 : Number(q.get('height') || Math.round(width * 9 / 16));
  canvas.width = width, canvas.height = height;
  canvas.style.display = 'block';
  const gl = canvas.getContext('webgl2', {antialias: false, preserveDrawingBuffer: true, premultipliedAlpha: false});
  const pv = new Preview(gl, data.site, data.sources, data.meshes, data.colors, data.depths, data.scenes);
  pv.mode = Math.max(0, MODES.indexOf(q.get('mode') || 'shaded'));
  if (q.get('probe')) pv.selected = Math.max(0, data.site.probes.findIndex((p) => p.name === q.get('probe')));
  if (q.get('mesh') === 'dense' && pv.meshes.dense) pv.meshName = 'dense';
  pv.blend = Math.max(1, Math.min(4, Number(q.get('blend') || 1)));
  const at = pv.rel(parseVec(q.get('at') || data.site.views[0] || data.site.probes[0].position));
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  const one = new Uint8Array(4);
  const draw = () => {
    if (equirect) pv.equirectFrame(at, width);
    else pv.pinhole(at, Number(q.get('yaw') || 0), Number(q.get('pitch') || 0), Number(q.get('fov') || 90), width, height);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, one);  // waits for the frame
  };
  // frames=N: a warm-up frame (shader compilation, uploads), then the mean of N.
  const frames = Math.max(1, Number(q.get('frames') || 1));
  if (frames > 1) draw();
  const t0 = performance.now();
  for (let i = 0; i < frames; ++i) draw();
  const ms = (performance.now() - t0) / frames;
  if (q.get('opaque')) {  // for pictures: the sky's colour kept, coverage dropped
    gl.colorMask(false, false, false, true);
    gl.clearColor(0, 0, 0, 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
    gl.colorMask(true, true, true, true);
  }
  const pixels = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  const rows = new Uint8Array(pixels.length);  // top row first, as image files
  for (let y = 0; y < height; ++y) rows.set(pixels.subarray((height - 1 - y) * width * 4, (height - y) * width * 4), y * width * 4);
  window.panoprepCapture = {width, height, ms, pixels: rows};
  document.title = 'panoprep-ready';
}

// ---------------------------------------------------------------- walking
function inside(volumes, p) {
  return volumes.some((v) => p.every((x, i) => x >= v.min[i] && x <= v.max[i]));
}

function walk(data) {
  const canvas = document.getElementById('view');
  const gl = canvas.getContext('webgl2', {antialias: false});
  const pv = new Preview(gl, data.site, data.sources, data.meshes, data.colors, data.depths, data.scenes);
  const s = data.site;
  const places = [...s.views.map((v, i) => ['view ' + i, v]), ...s.probes.map((p) => ['probe ' + p.name, p.position])];
  let eye = places.length ? [...places[0][1]] : [0, EYE_HEIGHT, 0];
  let yaw = 0, pitch = 0;
  const keys = new Set();
  const ui = document.getElementById('ui');
  const select = (id, options, on) => {
    const el = document.getElementById(id);
    options.forEach((o, i) => el.add(new Option(o, i)));
    el.onchange = () => on(Number(el.value));
  };
  select('mode', MODES, (i) => { pv.mode = i; legend(); });
  select('place', places.map((p) => p[0]), (i) => { eye = [...places[i][1]]; });
  select('selected', s.probes.map((p) => p.name), (i) => { pv.selected = i; });
  select('mesh', Object.keys(pv.meshes), (i) => { pv.meshName = Object.keys(pv.meshes)[i]; });
  select('blend', ['the best probe', 'blend of 2', 'blend of 3', 'blend of 4'], (i) => { pv.blend = i + 1; });
  function legend() {
    const el = document.getElementById('legend');
    const sw = (c, t) => '<span class="sw" style="background:rgb(' + c.map((x) => Math.round(255 * x)).join(',') + ')"></span>' + t;
    const palette = [[0.9, 0.1, 0.29], [0.24, 0.71, 0.29], [0.26, 0.39, 0.85], [1, 0.88, 0.1], [0.96, 0.51, 0.19],
                     [0.57, 0.12, 0.71], [0.27, 0.94, 0.94], [0.94, 0.2, 0.9], [0.74, 0.96, 0.05], [0.98, 0.75, 0.83],
                     [0, 0.5, 0.5], [0.67, 0.43, 0.16]];
    const texts = {
      'shaded': 'colour projected from the best visible probe',
      'probe-index': s.probes.map((p, i) => sw(palette[i % 12], p.name)).join(' ') + ' ' + sw([0.15, 0.15, 0.15], 'no probe'),
      'visible-count': sw([0.9, 0.1, 0.1], 'no probe sees it') + ' ' + sw([0.27, 0, 0.33], 'one') + ' ' + sw([0.99, 0.91, 0.14], 'all'),
      'incidence': sw([0.27, 0, 0.33], 'head-on') + ' ' + sw([0.99, 0.91, 0.14], 'grazing'),
      'uv': 'the chosen probe\'s lat-long coordinates (red u, green v)',
      'fallback': sw([0.55, 0.55, 0.55], 'a probe') + sw([0.15, 0.35, 1], 'global probe') + sw([0.1, 0.9, 0.9], 'vertex-alpha probe') +
                  sw([0.15, 0.85, 0.2], 'vertex colour') + sw([1, 0.1, 0.8], 'flat colour'),
      'probe-coverage': 'what the selected probe sees, in its colour; grey: it does not',
    };
    el.innerHTML = texts[MODES[pv.mode]];
  }
  legend();
  addEventListener('keydown', (e) => keys.add(e.key.toLowerCase()));
  addEventListener('keyup', (e) => keys.delete(e.key.toLowerCase()));
  let drag = null;
  canvas.addEventListener('mousedown', (e) => { drag = [e.clientX, e.clientY]; });
  addEventListener('mouseup', () => { drag = null; });
  addEventListener('mousemove', (e) => {
    if (!drag) return;
    yaw += (e.clientX - drag[0]) * 0.25;
    pitch = Math.max(-89, Math.min(89, pitch - (e.clientY - drag[1]) * 0.25));
    drag = [e.clientX, e.clientY];
  });
  let last = performance.now(), avg = 16;
  const sync = new Uint8Array(4);
  function frame(now) {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    const speed = (keys.has('shift') ? 4 : 1.4) * dt, y = yaw * Math.PI / 180;
    const fwd = [Math.sin(y), 0, -Math.cos(y)], right = [Math.cos(y), 0, Math.sin(y)];
    const move = [0, 0, 0];
    if (keys.has('w')) move.forEach((_, i) => move[i] += fwd[i]);
    if (keys.has('s')) move.forEach((_, i) => move[i] -= fwd[i]);
    if (keys.has('d')) move.forEach((_, i) => move[i] += right[i]);
    if (keys.has('a')) move.forEach((_, i) => move[i] -= right[i]);
    const next = eye.map((x, i) => x + move[i] * speed);
    // Kept inside the walk volumes (when the layout has any).
    if (!s.walk_volumes.length || inside(s.walk_volumes, next)) eye = next;
    canvas.width = canvas.clientWidth, canvas.height = canvas.clientHeight;
    // The frame's cost: drawn, then waited for (a one-pixel read), since
    // the time between frames need not include the GPU's work.
    const t0 = performance.now();
    pv.pinhole(pv.rel(eye), yaw, pitch, 75, canvas.width, canvas.height);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, sync);
    avg = 0.9 * avg + 0.1 * (performance.now() - t0);
    document.getElementById('stats').textContent = avg.toFixed(1) + ' ms a frame (' + canvas.width + ' x ' + canvas.height +
        '), at ' + eye.map((x) => x.toFixed(2)).join(', ');
    requestAnimationFrame(frame);
  }
  ui.style.display = 'block';
  requestAnimationFrame(frame);
}

(async () => {
  const q = new URLSearchParams(location.search);
  try {
    const data = await load('');
    if (q.get('capture')) await capture(q, data);
    else walk(data);
  } catch (e) {
    document.getElementById('stats').textContent = 'error: ' + e.message;
    console.error('panoprep preview: ' + e.message);
    document.title = 'panoprep-error';
  }
})();
