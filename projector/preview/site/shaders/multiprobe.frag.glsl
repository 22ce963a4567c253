#version 300 es
// panoprep multiprobe projection, one fragment: the algorithm of the CPU
// renderer (projector/render/renderer.h), written to be ported to an engine.
//
// Inputs per fragment: the surface point (scene-relative metres), its flat
// geometric normal and the vertex colour. Per probe: its position, the log of
// its weight, its influence volumes, its 360 colour image (one layer of an
// sRGB texture array, mipmapped) and its depth map (one layer of an R32F
// texture array: lat-long W x W/2, or a cube map's six faces side by side,
// +X -X +Y -Y +Z -Z; the values the encoding gives back, +inf = no surface).
//
// Steps:
//  1. score every probe (a log-cost, lowest wins): footprint ratio, the angle
//     between the viewer's ray and the probe's, incidence, weight, influence;
//  2. test each probe's visibility against its depth map (the largest of the
//     2 x 2 texels around the lookup, with a bias of a constant, a slope
//     term and the encoding's relative error);
//  3. colour from the best visible probe's image at a footprint-matched
//     level of detail (or a soft blend of the best k, unstructured-lumigraph
//     weights); where no probe sees the point, fall back to the
//     global probe, the vertex-alpha probe, the vertex colour, then the
//     layout's flat colour;
//  4. the debug view modes replace the colour.
// Output: sRGB-encoded colour, alpha 1 (coverage).
//
// Limits: MAX_PROBES probes (set by the page from the GPU's limits; the
// original shader ran 9), MAX_VOLUMES influence volumes in all.
precision highp float;
precision highp int;
precision highp sampler2DArray;

#ifndef MAX_PROBES
#define MAX_PROBES 16
#endif
#define MAX_BLEND 4
#ifndef MAX_VOLUMES
#define MAX_VOLUMES 32
#endif
const float NO_SURFACE = 3.0e38;  // stored distances at or above this: nothing there

uniform int uProbeCount;
uniform vec3 uProbePos[MAX_PROBES];       // scene-relative
uniform float uProbeLogWeight[MAX_PROBES];
uniform int uProbeVolumeStart[MAX_PROBES];  // this probe's volumes: [start, start + count)
uniform int uProbeVolumeCount[MAX_PROBES];
uniform vec3 uVolumeMin[MAX_VOLUMES];
uniform vec3 uVolumeMax[MAX_VOLUMES];
uniform float uVolumeWeight[MAX_VOLUMES];
uniform float uOutsideVolume;  // influence of a probe with volumes, none containing the point

uniform vec4 uScore;  // weights: resolution, closer, angle, incidence (probe_score.h)
uniform vec4 uBias;   // depth test, each x the distance: distance, slope, relative; max slope tan (depth_map.h)
// Per probe, the depth encoding's relative error (depth_map.h encoding_relative_error):
// rel(d) = uRelError + uRelErrorOverD / max(d, 1e-3); f32 1e-6, f16 4.9e-4,
// u16 ln(far/near)/65534, rgba8 2 far/65025 over d.
uniform float uRelError[MAX_PROBES];
uniform float uRelErrorOverD[MAX_PROBES];
uniform int uDepthKind;        // 0 lat-long, 1 cube map
uniform int uDepthWidth, uDepthHeight, uDepthRes;  // texel grid; res = lat-long width or cube face size
uniform sampler2DArray uDepth;
// The images' own depth (Probe::scene_depth) on the same grid, -1 where a
// probe has none; a probe whose image shows another surface there costs
// uOtherSurface.x more (beyond the relative tolerance uOtherSurface.y).
uniform sampler2DArray uSceneDepth;
uniform bool uHasSceneDepth;
uniform vec2 uOtherSurface;
uniform mediump sampler2DArray uColor;
uniform float uColorHeight;  // H of the probes' W x H images
uniform float uExactAngle;   // half a texel: a probe looking along the viewer's ray sees what it sees

uniform int uGlobalProbe;  // -1: none
uniform bool uHasVertexColors;
uniform vec3 uFallbackColor;  // linear; black when the layout has none

uniform vec3 uEye;          // the viewer, scene-relative
uniform float uPixelAngle;  // pinhole: a pixel's angle (radians); <= 0: equirect of uEquirectWidth
uniform float uEquirectWidth;
uniform int uMode;  // 0 shaded, 1 probe-index, 2 visible-count, 3 incidence, 4 uv, 5 fallback, 6 probe coverage
uniform int uBlend;  // 1: the best probe; k > 1 (<= MAX_BLEND): a soft blend of the best k
uniform vec2 uAgreement;  // a blend's weights by how its candidates agree: (agree, detail), blend_weights.h
uniform int uSelectedProbe;  // probe coverage mode

in vec3 vPos;
flat in vec3 vNormal;
in vec4 vColor;
out vec4 outColor;

// Dark blue -> teal -> yellow (renderer.cpp ramp()).
vec3 ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  vec3 a = vec3(0.27, 0.0, 0.33), b = vec3(0.13, 0.57, 0.55), c = vec3(0.99, 0.91, 0.14);
  return t < 0.5 ? mix(a, b, t * 2.0) : mix(b, c, t * 2.0 - 1.0);
}

vec3 probeColor(int i) {
  const vec3 palette[12] = vec3[12](vec3(0.90, 0.10, 0.29), vec3(0.24, 0.71, 0.29), vec3(0.26, 0.39, 0.85),
                                    vec3(1.00, 0.88, 0.10), vec3(0.96, 0.51, 0.19), vec3(0.57, 0.12, 0.71),
                                    vec3(0.27, 0.94, 0.94), vec3(0.94, 0.20, 0.90), vec3(0.74, 0.96, 0.05),
                                    vec3(0.98, 0.75, 0.83), vec3(0.00, 0.50, 0.50), vec3(0.67, 0.43, 0.16));
  if (i < 0) return vec3(0.2);
  vec3 c = palette[i % 12];
  return i < 12 ? c : c * ((i / 12) % 2 == 1 ? 0.6 : 1.0);
}

// Fallback view colours: none, global probe, vertex probe, vertex colour, flat.
vec3 fallbackColor(int f) {
  if (f == 0) return vec3(0.55);
  if (f == 1) return vec3(0.15, 0.35, 1.0);
  if (f == 2) return vec3(0.1, 0.9, 0.9);
  if (f == 3) return vec3(0.15, 0.85, 0.2);
  return vec3(1.0, 0.1, 0.8);
}

// The contract's lat-long coordinates of a unit direction: u right from -Z
// through +X, v down from straight up; the seam at +Z.
vec2 latlongUv(vec3 d) {
  float lon = atan(d.x, -d.z);
  float lat = atan(d.y, length(d.xz));
  float u = (lon + PI) / (2.0 * PI);
  return vec2(u >= 1.0 ? u - 1.0 : u, (0.5 * PI - lat) / PI);
}

// Face and face coordinates (s, t) of a direction (cubemap.h, OpenGL's table).
vec3 cubeCoords(vec3 d) {
  vec3 a = abs(d);
  float face, sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0.0 ? 0.0 : 1.0; ma = a.x; sc = d.x >= 0.0 ? -d.z : d.z; tc = -d.y;
  } else if (a.y >= a.z) {
    face = d.y >= 0.0 ? 2.0 : 3.0; ma = a.y; sc = d.x; tc = d.y >= 0.0 ? d.z : -d.z;
  } else {
    face = d.z >= 0.0 ? 4.0 : 5.0; ma = a.z; sc = d.z >= 0.0 ? d.x : -d.x; tc = -d.y;
  }
  return vec3(face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0));
}

float depthAt(int x, int y, int k) { return texelFetch(uDepth, ivec3(x, y, k), 0).r; }

// The largest stored distance of the 2 x 2 texels around direction d (lat-long
// wraps at the seam, cube faces clamp at their edges); `angle` gets a texel's
// angle.
float depthMax2x2(int k, vec3 d, out float angle) {
  int x0, x1, y0, y1;
  if (uDepthKind == 0) {
    vec2 uv = latlongUv(d);
    float fx = uv.x * float(uDepthWidth) - 0.5, fy = uv.y * float(uDepthHeight) - 0.5;
    x0 = int(floor(fx));
    x1 = x0 + 1;
    x0 = x0 < 0 ? x0 + uDepthWidth : (x0 >= uDepthWidth ? x0 - uDepthWidth : x0);
    x1 = x1 >= uDepthWidth ? x1 - uDepthWidth : x1;
    y0 = clamp(int(floor(fy)), 0, uDepthHeight - 1);
    angle = PI / float(uDepthHeight);
  } else {
    vec3 c = cubeCoords(d);
    float fx = c.y * float(uDepthRes) - 0.5, fy = c.z * float(uDepthRes) - 0.5;
    x0 = clamp(int(floor(fx)), 0, uDepthRes - 1);
    x1 = min(x0 + 1, uDepthRes - 1);
    x0 += int(c.x) * uDepthRes;
    x1 += int(c.x) * uDepthRes;
    y0 = clamp(int(floor(fy)), 0, uDepthHeight - 1);
    angle = 2.0 / float(uDepthRes);
  }
  y1 = min(y0 + 1, uDepthHeight - 1);
  return max(max(depthAt(x0, y0, k), depthAt(x1, y0, k)), max(depthAt(x0, y1, k), depthAt(x1, y1, k)));
}

// The texel of the depth grid that direction d falls in (DepthMap::lookup).
ivec2 depthTexel(vec3 d) {
  if (uDepthKind == 0) {
    vec2 uv = latlongUv(d);
    return ivec2(clamp(int(floor(uv.x * float(uDepthWidth))), 0, uDepthWidth - 1),
                 clamp(int(floor(uv.y * float(uDepthHeight))), 0, uDepthHeight - 1));
  }
  vec3 c = cubeCoords(d);
  return ivec2(clamp(int(floor(c.y * float(uDepthRes))), 0, uDepthRes - 1) + int(c.x) * uDepthRes,
               clamp(int(floor(c.z * float(uDepthRes))), 0, uDepthRes - 1));
}

// Whether probe k's image shows another surface than the point at `dist`
// along d: its scene depth there is more than the tolerance off (renderer.cpp).
bool showsOtherSurface(int k, vec3 d, float dist) {
  if (!uHasSceneDepth) return false;
  float s = texelFetch(uSceneDepth, ivec3(depthTexel(d), k), 0).r;
  if (s < 0.0) return false;  // this probe has none
  float ratio = s / dist;     // +inf: the image shows no surface there
  return !(ratio >= 1.0 - uOtherSurface.y && ratio <= 1.0 + uOtherSurface.y);
}

// Whether probe k sees the point at `dist` along unit `d` (depth_map.h
// visible_given): not behind what its depth map stores, within the bias.
bool sees(int k, vec3 d, float dist, float cosInc) {
  float angle;
  float stored = depthMax2x2(k, d, angle);
  if (!(stored < NO_SURFACE)) return true;  // nothing stored: nothing in front
  float c = clamp(abs(cosInc), 1e-3, 1.0);
  float tanInc = min(sqrt(1.0 - c * c) / c, uBias.w);
  float rel = uRelError[k] + uRelErrorOverD[k] / max(dist, 1e-3);
  float bias = (uBias.x + uBias.y * angle * tanInc + uBias.z * rel) * dist;
  return dist <= stored + bias;
}

// -ln(influence) of probe k at p: the largest weight of its volumes that
// contain p (0 without volumes; uOutsideVolume when none contains it).
float influenceCost(int k, vec3 p) {
  int n = uProbeVolumeCount[k];
  if (n == 0) return 0.0;
  float w = 0.0;
  for (int j = 0; j < MAX_VOLUMES; ++j) {
    if (j >= n) break;
    int v = uProbeVolumeStart[k] + j;
    if (all(greaterThanEqual(p, uVolumeMin[v])) && all(lessThanEqual(p, uVolumeMax[v]))) w = max(w, uVolumeWeight[v]);
  }
  if (w <= 0.0) w = uOutsideVolume;
  return -log(max(w, 1e-6));
}

// The probe's colour at the footprint-matched level of detail: log2 of the
// footprint's side in texels (renderer.cpp footprint_lod()).
float probeLod(vec3 d, float dist, float cosInc, float t, float cosView, float pixelAngle) {
  float cos2Lat = max(d.x * d.x + d.z * d.z, 1.0 / (uColorHeight * uColorHeight));
  float ratio = pixelAngle * t * sqrt(max(cosInc, 0.05) / cosView) / dist * (uColorHeight / PI);
  return max(log2(ratio) - 0.25 * log2(cos2Lat), 0.0);
}

vec3 probeLookup(int k, vec3 d, float dist, float cosInc, float t, float cosView, float pixelAngle) {
  return textureLod(uColor, vec3(latlongUv(d), float(k)), probeLod(d, dist, cosInc, t, cosView, pixelAngle)).rgb;
}

// The lookup's colour and, when the blend's agreement uses it, its local
// detail: |colour - the lookup two levels coarser|^2, colours clamped to
// [0, 1] (blend_weights.h); 0 otherwise.
vec4 probeLookupDetail(int k, vec3 d, float dist, float cosInc, float t, float cosView, float pixelAngle) {
  vec3 uvw = vec3(latlongUv(d), float(k));
  float lod = probeLod(d, dist, cosInc, t, cosView, pixelAngle);
  vec3 c = textureLod(uColor, uvw, lod).rgb;
  if (!(uAgreement.x > 0.0 && uAgreement.y > 0.0)) return vec4(c, 0.0);
  vec3 e = clamp(c, 0.0, 1.0) - clamp(textureLod(uColor, uvw, lod + 2.0).rgb, 0.0, 1.0);
  return vec4(c, dot(e, e));
}

void main() {
  vec3 p = vPos;
  vec3 toP = p - uEye;
  float t = length(toP);
  vec3 vdir = toP / max(t, 1e-20);
  vec3 n = normalize(vNormal);
  if (dot(n, vdir) > 0.0) n = -n;  // the side the viewer sees
  float cosView = max(-dot(n, vdir), 0.05);
  float logFootprint = log(t / cosView);
  float pixelAngle = uPixelAngle;
  if (pixelAngle <= 0.0) {  // equirect: a pixel's side at this latitude
    float cosLat = max(length(vdir.xz), 1e-6);
    pixelAngle = sqrt((2.0 * PI / uEquirectWidth) * (2.0 * PI / uEquirectWidth) * cosLat);
  }

  // 1-2. Score every probe; keep the visible ones of lowest cost in order
  // (ties: the lower index; as many as the blend needs, and one more for its
  // threshold), and count the visible ones.
  int want = uBlend > 1 ? min(uBlend, MAX_BLEND) + 1 : 1;
  int nbest = 0, visible = 0;
  float cCost[MAX_BLEND + 1], cDist[MAX_BLEND + 1], cCos[MAX_BLEND + 1];
  int cProbe[MAX_BLEND + 1];
  vec3 cDir[MAX_BLEND + 1];
  bool selectedSees = false;
  for (int k = 0; k < MAX_PROBES; ++k) {
    if (k >= uProbeCount) break;
    vec3 v = p - uProbePos[k];
    float dist = length(v);
    vec3 d = v / max(dist, 1e-20);
    float cosInc = -dot(n, d);
    if (!(dist > 1e-6 && cosInc > 0.0)) continue;  // at the probe, or seeing the back
    float angle = acos(clamp(dot(vdir, d), -1.0, 1.0));
    float lr = log(dist / max(cosInc, 0.05)) - logFootprint;
    float cost = (lr > 0.0 ? uScore.x : uScore.y) * lr + uScore.z * angle + uScore.w * (1.0 - cosInc) -
                 uProbeLogWeight[k];
    if (angle < uExactAngle) cost = -1e30;
    cost += influenceCost(k, p);
    if (!sees(k, d, dist, cosInc)) continue;
    ++visible;
    if (showsOtherSurface(k, d, dist)) cost += uOtherSurface.x;
    if (k == uSelectedProbe) selectedSees = true;
    // Insert in order of cost; later probes go after equal costs.
    int at = nbest;
    while (at > 0 && cCost[at - 1] > cost) --at;
    if (at >= want) continue;
    for (int j = min(nbest, want - 1); j > at; --j)
      cCost[j] = cCost[j - 1], cDist[j] = cDist[j - 1], cCos[j] = cCos[j - 1], cProbe[j] = cProbe[j - 1],
      cDir[j] = cDir[j - 1];
    cCost[at] = cost, cDist[at] = dist, cCos[at] = cosInc, cProbe[at] = k, cDir[at] = d;
    nbest = min(nbest + 1, want);
  }
  int best = nbest > 0 ? cProbe[0] : -1;
  float bestCos = nbest > 0 ? cCos[0] : 1.0;
  vec3 bestDir = nbest > 0 ? cDir[0] : vec3(0.0, 1.0, 0.0);

  // 3. Colour, or the fallback chain.
  vec3 color;
  int fallback = 0, probe = best;
  if (best >= 0) {
    int kb = min(uBlend, nbest);
    if (kb <= 1) {
      color = probeLookup(best, bestDir, cDist[0], bestCos, t, cosView, pixelAngle);
    } else {
      // Soft weights falling with the log-cost above the best, cut to zero at
      // the next-best candidate (the unstructured-lumigraph threshold), and
      // with a candidate's disagreement with the best (blend_weights.h).
      float thresh = nbest > kb ? cCost[kb] : cCost[kb - 1] + 1.0;
      float span = max(thresh - cCost[0], 1e-4), wsum = 0.0;
      vec3 acc = vec3(0.0);
      vec4 first = vec4(0.0);
      for (int j = 0; j < MAX_BLEND; ++j) {
        if (j >= kb) break;
        float w = max(1.0 - (cCost[j] - cCost[0]) / span, 0.0) + (j == 0 ? 1e-3 : 0.0);
        vec4 c = probeLookupDetail(cProbe[j], cDir[j], cDist[j], cCos[j], t, cosView, pixelAngle);
        if (j == 0) first = c;
        if (j > 0 && uAgreement.x > 0.0) {
          vec3 e = clamp(c.rgb, 0.0, 1.0) - clamp(first.rgb, 0.0, 1.0);
          float tol2 = uAgreement.x * uAgreement.x + uAgreement.y * uAgreement.y * (first.a + c.a);
          w *= exp(-dot(e, e) / tol2);
        }
        acc += w * c.rgb;
        wsum += w;
      }
      color = acc / wsum;
    }
  } else if (uGlobalProbe >= 0) {
    fallback = 1;
    probe = uGlobalProbe;
    color = textureLod(uColor, vec3(latlongUv(normalize(p - uProbePos[uGlobalProbe])), float(uGlobalProbe)), 0.0).rgb;
  } else if (uHasVertexColors) {
    int idx = int(floor(vColor.a * 255.0 + 0.5)) - 1;  // alpha = probe index + 1 over 255 names a probe
    if (idx >= 0 && idx < 254 && idx < uProbeCount) {
      fallback = 2;
      probe = idx;
      color = textureLod(uColor, vec3(latlongUv(normalize(p - uProbePos[idx])), float(idx)), 0.0).rgb;
    } else {
      fallback = 3;
      color = vColor.rgb;
    }
  } else {
    fallback = 4;
    color = uFallbackColor;
  }

  // 4. Debug views, shaded by the view angle so that shapes stay readable.
  float shade = 0.45 + 0.55 * cosView;
  if (uMode == 1) {
    color = (fallback == 0 ? probeColor(probe) : vec3(0.15)) * shade;
  } else if (uMode == 2) {
    color = (visible == 0 ? vec3(0.9, 0.1, 0.1) : ramp(float(visible - 1) / float(max(uProbeCount - 1, 1)))) * shade;
  } else if (uMode == 3) {
    color = (best >= 0 ? ramp(acos(clamp(bestCos, 0.0, 1.0)) / (0.5 * PI)) : vec3(0.15)) * shade;
  } else if (uMode == 4) {
    color = best >= 0 ? vec3(latlongUv(bestDir), 0.0) : vec3(0.0, 0.0, 0.3);
  } else if (uMode == 5) {
    color = fallbackColor(fallback) * shade;
  } else if (uMode == 6) {
    color = (selectedSees ? probeColor(uSelectedProbe) : vec3(0.25)) * shade;
  }
  outColor = vec4(srgb(color), 1.0);
}
