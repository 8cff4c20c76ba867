// Renderer: OSMesa context, shaders, and the frame: sky, globe or terrain patch, base
// structures, vessels, glow, then the 2-D overlay.
#define GL_GLEXT_PROTOTYPES 1
// osmesa.h brings gl.h, which glext.h needs first.
#include <GL/osmesa.h>
//
#include <GL/glext.h>

#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <vector>

#include "render/mesh.hpp"
#include "render/overlay.hpp"
#include "render/terrain_mesh.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"

namespace drm1::render {
namespace {

using Mat4f = Eigen::Matrix4f;
using Mat3f = Eigen::Matrix3f;
using Vec3f = Eigen::Vector3f;

constexpr double kFarM = 1e9;
constexpr double kNearM = 0.1;
constexpr double kPatchBelowAglM = 120e3;  // terrain patch while the camera is lower than this
constexpr double kGlobeAboveAglM = 60e3;   // the globe from here up
constexpr int kGlobeRows = 180;

// ---- shaders ------------------------------------------------------------------------------
// One set of sources for GLSL 3.30 (core or compatibility) and 1.20 (old compatibility
// contexts): the header maps in/out and the fragment output.

const char* kHeader330Vs = "#version 330\n#define ATTR(n) layout(location = n) in\n";
const char* kHeader330Fs =
    "#version 330\nout vec4 frag_colour;\n#define FRAG frag_colour\n#define TEX texture\n";
const char* kHeader120Vs = "#version 120\n#define ATTR(n) attribute\n#define out varying\n";
const char* kHeader120Fs =
    "#version 120\n#define in varying\n#define FRAG gl_FragColor\n#define TEX texture2D\n";

const char* kCommon = R"(
const float R = 3390000.0;
const float H = 11100.0;
// Extinction per metre of air column at reference density: with the scale height it gives a
// vertical optical depth ~0.5 from the Isidis plains (4 km below the sphere), Mars' usual dust.
const float KAPPA = 3.2e-5;
const vec3 BUTTERSCOTCH = vec3(0.80, 0.57, 0.36);
float hash13(vec3 p) {
  p = fract(p * 0.1031);
  p += dot(p, p.zyx + 31.32);
  return fract((p.x + p.y) * p.z);
}
// Chapman's grazing-incidence function by the erfcx approximation 2 / (sqrt(pi)(y + sqrt(y^2 + 4/pi))).
float chapman(float x, float mu) {
  float y = sqrt(0.5 * x) * mu;
  return sqrt(2.0 * x) / (y + sqrt(y * y + 1.2732395));
}
// Air column (reference-density metres) from radius r along a ray of zenith cosine mu, to space.
float column_to_space(float r, float mu) {
  float h = max(r - R, -9000.0);
  if (mu >= 0.0) return H * exp(-h / H) * chapman((R + h) / H, mu);
  float rb = r * sqrt(max(1.0 - mu * mu, 0.0));
  float hb = max(rb - R, -9000.0);
  return 2.0 * H * exp(-hb / H) * chapman((R + hb) / H, 0.0) - H * exp(-h / H) * chapman((R + h) / H, -mu);
}
float daylight(float mu_sun) { return smoothstep(-0.14, 0.18, mu_sun); }
)";

const char* kSkyVs = R"(
ATTR(0) vec2 a_ndc;
out vec2 v_ndc;
// At the far plane: drawn after the solids, the sky shades only the pixels they left.
void main() { v_ndc = a_ndc; gl_Position = vec4(a_ndc, 1.0, 1.0); }
)";

const char* kSkyFs = R"(
in vec2 v_ndc;
uniform mat3 u_cam_rot;  // camera axes to P
uniform vec2 u_tan;
uniform vec3 u_cam;
uniform vec3 u_sun;
void main() {
  vec3 d = normalize(u_cam_rot * vec3(v_ndc.x * u_tan.x, v_ndc.y * u_tan.y, -1.0));
  float rc = length(u_cam);
  vec3 up = u_cam / rc;
  float mu = dot(d, up);
  float tau = KAPPA * column_to_space(rc, mu);
  // Scattering happens where the ray meets most air: near the camera looking up, at the
  // tangent point looking at the limb from above.
  vec3 where = up;
  if (mu < 0.0) where = normalize(u_cam - d * dot(u_cam, d));
  float day = daylight(dot(where, u_sun));
  float haze = 1.0 - exp(-3.0 * tau);
  vec3 sky = BUTTERSCOTCH * haze * day * 1.05;
  float cs = dot(d, u_sun);
  // Mars' blue glow around the sun, strongest low in the sky.
  sky += vec3(0.30, 0.45, 0.70) * pow(max(cs, 0.0), 10.0) * haze * smoothstep(-0.12, 0.05, dot(up, u_sun)) * 0.8;
  float trans = exp(-tau);
  sky += vec3(1.0, 0.96, 0.88) * (smoothstep(0.99997, 0.999985, cs) + 0.35 * pow(max(cs, 0.0), 600.0)) * trans;
  float lum = dot(sky, vec3(0.3, 0.5, 0.2));
  float s = hash13(floor(d * 360.0));
  if (s > 0.9972) sky += vec3(0.85) * (s - 0.9972) / 0.0028 * (1.0 - clamp(lum * 8.0, 0.0, 1.0)) * trans;
  FRAG = vec4(min(sky, vec3(1.0)), 1.0);
}
)";

// Lighting and haze vary slowly over a surface, so the vertex shader computes them and the
// fragment shader keeps only what changes per pixel: the normal, texture, and depth.
const char* kLitVs = R"(
ATTR(0) vec3 a_pos;
ATTR(1) vec3 a_nrm;
ATTR(2) vec4 a_col;
uniform mat4 u_model;  // owner frame to P axes, origin at the eye
uniform mat4 u_vp;
uniform vec3 u_cam;
uniform vec3 u_sun;
uniform float u_bounce;   // ground-bounce light: 1 for vessels, 0 for the ground itself
out vec3 v_rel;
out vec3 v_nrm;
out vec4 v_col;
out vec3 v_local;
out float v_logz;
out float v_trans;
out vec3 v_haze;
out vec3 v_sun_col;
out vec3 v_ambient;
// Air column along the straight segment between two heights (exact for a flat atmosphere).
float segment_column(float dist, float h0, float h1) {
  h0 = clamp(h0, -9000.0, 400000.0);
  h1 = clamp(h1, -9000.0, 400000.0);
  float e0 = exp(-h0 / H);
  float dh = h1 - h0;
  if (abs(dh) < 1.0) return dist * e0;
  return dist * H * (e0 - exp(-h1 / H)) / dh;
}
void main() {
  vec4 rel = u_model * vec4(a_pos, 1.0);
  v_rel = rel.xyz;
  v_nrm = mat3(u_model) * a_nrm;
  v_col = a_col;
  v_local = a_pos;
  gl_Position = u_vp * rel;
  v_logz = 1.0 + gl_Position.w;

  vec3 p = u_cam + v_rel;
  float rp = length(p);
  vec3 up = p / rp;
  float hp = rp - R;
  float hc = length(u_cam) - R;
  float mu = dot(up, u_sun);
  // A little less than the sky's extinction: surface detail still shows through from orbit.
  v_trans = exp(-0.7 * KAPPA * segment_column(length(v_rel), hc, hp));
  v_haze = BUTTERSCOTCH * daylight(mu) * 0.95 * (1.0 - v_trans);
  // The planet's shadow, softened over the terminator's twilight.
  float b = dot(p, u_sun);
  float vis = 1.0;
  if (b < 0.0) vis = smoothstep(R - 40000.0, R + 40000.0, sqrt(max(dot(p, p) - b * b, 0.0)));
  float air = clamp(exp(-max(hp, -9000.0) / H), 0.0, 2.0);
  float redden = clamp(air, 0.0, 1.0) * (1.0 - smoothstep(0.0, 0.35, mu));
  v_sun_col = mix(vec3(1.05, 1.0, 0.94), vec3(1.0, 0.55, 0.32), redden) * vis;
  // Sky light in the air, light thrown back by the sunlit ground below (what lets a shell's
  // lee side read in orbit), and a little everywhere so nothing is pure black.
  vec3 n = normalize(v_nrm);
  v_ambient = BUTTERSCOTCH * 0.42 * daylight(mu) * clamp(air * 1.5, 0.0, 1.0) +
              vec3(0.30, 0.19, 0.12) * daylight(mu) * (0.5 - 0.5 * dot(n, up)) * u_bounce +
              vec3(0.03, 0.027, 0.025);
}
)";

const char* kLitFs = R"(
in vec3 v_rel;
in vec3 v_nrm;
in vec4 v_col;
in vec3 v_local;
in float v_logz;
in float v_trans;
in vec3 v_haze;
in vec3 v_sun_col;
in vec3 v_ambient;
uniform vec3 u_sun;
uniform float u_fc;       // log depth: 2 / log2(far + 1)
uniform float u_detail;   // terrain texture strength
uniform vec2 u_noise_off;
uniform vec3 u_tan_n;     // the terrain patch's north and east, for texture coordinates
uniform vec3 u_tan_e;
uniform sampler2D u_noise;
uniform vec2 u_depth_range;  // the slice of the depth buffer this draw writes
uniform int u_mode;       // 0 lit, 1 additive glow, 2 lines
void main() {
  vec3 colour;
  if (u_mode == 1) {
    colour = v_col.rgb * v_trans;
  } else {
    vec3 albedo = v_col.rgb;
    if (u_detail > 0.0) {
      // Three scales of one mipmapped noise tile (mipmaps keep the far ground from shimmering).
      float dist = length(v_rel);
      vec2 q = vec2(dot(v_local, u_tan_n), dot(v_local, u_tan_e)) + u_noise_off;
      float d1 = 1.0 - smoothstep(60.0, 600.0, dist);
      float d2 = 1.0 - smoothstep(500.0, 6000.0, dist);
      albedo *= 1.0 + u_detail * (0.45 * (TEX(u_noise, q * (1.0 / 96.0)).r - 0.5) * d1 +
                                   0.55 * (TEX(u_noise, q * (1.0 / 1400.0)).r - 0.5) * d2 +
                                   0.6 * (TEX(u_noise, q * (1.0 / 21000.0)).r - 0.5));
    }
    float lambert = 1.0;
    if (u_mode != 2) {
      vec3 n = normalize(v_nrm);
      if (!gl_FrontFacing) n = -n;
      lambert = max(dot(n, u_sun), 0.0);
    }
    colour = albedo * (v_sun_col * lambert + v_ambient);
    colour = mix(colour, v_col.rgb, v_col.a);
    colour = colour * v_trans + v_haze;
  }
  FRAG = vec4(colour, 1.0);
  gl_FragDepth = u_depth_range.x + (u_depth_range.y - u_depth_range.x) * (log2(v_logz) * 0.5 * u_fc);
}
)";

struct Program {
  GLuint id = 0;
  std::map<std::string, GLint> uniforms;
  GLint loc(const char* name) {
    auto it = uniforms.find(name);
    if (it != uniforms.end()) return it->second;
    return uniforms[name] = glGetUniformLocation(id, name);
  }
};

GLuint compile(GLenum type, const std::string& src) {
  const GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw RenderError(std::string("renderer shader does not compile: ") + log);
  }
  return s;
}

Program link(const std::string& vs, const std::string& fs, bool bind_attributes) {
  Program p;
  p.id = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p.id, v);
  glAttachShader(p.id, f);
  if (bind_attributes) {
    glBindAttribLocation(p.id, 0, "a_pos");
    glBindAttribLocation(p.id, 0, "a_ndc");
    glBindAttribLocation(p.id, 1, "a_nrm");
    glBindAttribLocation(p.id, 2, "a_col");
  }
  glLinkProgram(p.id);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p.id, sizeof log, nullptr, log);
    throw RenderError(std::string("renderer shaders do not link: ") + log);
  }
  return p;
}

// A mesh in GL buffers.
struct GpuMesh {
  GLuint vbo = 0, ibo = 0;
  GLsizei count = 0;
  void upload(const Mesh& m, GLenum usage) {
    if (!vbo) glGenBuffers(1, &vbo);
    if (!ibo) glGenBuffers(1, &ibo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(MeshVertex)),
                 m.vertices.data(), usage);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.data(), usage);
    count = static_cast<GLsizei>(m.indices.size());
  }
  void release() {
    if (vbo) glDeleteBuffers(1, &vbo);
    if (ibo) glDeleteBuffers(1, &ibo);
    vbo = ibo = 0;
    count = 0;
  }
};

Vec3f to_f(const Vec3& v) {
  return v.cast<float>();
}

// Model matrix: rotation R (owner to P) and the owner's origin relative to the eye, both from
// doubles, so nothing large ever reaches single precision.
Mat4f model_matrix(const Mat3& R, const Vec3& origin_P, const Vec3& eye_P) {
  Mat4f m = Mat4f::Identity();
  m.topLeftCorner<3, 3>() = R.cast<float>();
  m.topRightCorner<3, 1>() = to_f(origin_P - eye_P);
  return m;
}

// Local site frame (x north, y east, z down) to P.
Mat3 site_frame(double lon, double lat) {
  const Mat3 H = mars::R_PH(lon, lat);
  Mat3 R;
  R.col(0) = H.col(0);
  R.col(1) = H.col(1);
  R.col(2) = -H.col(2);
  return R;
}

}  // namespace

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  bool core = false;
  std::string profile;
  std::string description;
  std::vector<std::uint8_t> bootstrap = std::vector<std::uint8_t>(4);
  GLuint vao = 0;
  Program sky, lit;
  GLuint sky_vbo = 0;
  GLuint noise_tex = 0;
  GpuMesh dynamic, globe, patch_gpu;
  std::optional<TerrainPatch> patch;
  bool globe_ready = false;
  std::map<std::string, GpuMesh> bases;
  VesselMesh scratch;
  // The buffer OSMesa draws into, kept between frames: rebinding a new one each frame makes
  // Mesa reallocate and clear its depth buffer too.
  std::vector<std::uint8_t> frame;
  int frame_w = 0, frame_h = 0;

  Impl() {
    const int core_attribs[] = {OSMESA_FORMAT,
                                OSMESA_RGBA,
                                OSMESA_DEPTH_BITS,
                                24,
                                OSMESA_STENCIL_BITS,
                                0,
                                OSMESA_ACCUM_BITS,
                                0,
                                OSMESA_PROFILE,
                                OSMESA_CORE_PROFILE,
                                OSMESA_CONTEXT_MAJOR_VERSION,
                                3,
                                OSMESA_CONTEXT_MINOR_VERSION,
                                3,
                                0};
    ctx = OSMesaCreateContextAttribs(core_attribs, nullptr);
    core = ctx != nullptr;
    if (!ctx) ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!ctx) throw RenderError("OSMesa could create neither a core nor a compatibility context");
    profile = core ? "core" : "compatibility";
    make_current(bootstrap.data(), 1, 1);
    const auto str = [](GLenum e) {
      const auto* s = reinterpret_cast<const char*>(glGetString(e));
      return std::string(s ? s : "?");
    };
    description = str(GL_VERSION) + ", " + str(GL_RENDERER);
    const std::string glsl = str(GL_SHADING_LANGUAGE_VERSION);
    const bool modern = core || std::atof(glsl.c_str()) >= 3.3;
    const std::string vs_head = modern ? kHeader330Vs : kHeader120Vs;
    const std::string fs_head = modern ? kHeader330Fs : kHeader120Fs;
    sky = link(vs_head + kSkyVs, fs_head + kCommon + kSkyFs, !modern);
    lit = link(vs_head + kCommon + kLitVs, fs_head + kLitFs, !modern);
    if (core) {
      glGenVertexArrays(1, &vao);
      glBindVertexArray(vao);
    }
    make_noise_texture();
    const float tri[] = {-1.f, -1.f, 3.f, -1.f, -1.f, 3.f};
    glGenBuffers(1, &sky_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, sky_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof tri, tri, GL_STATIC_DRAW);
  }

  ~Impl() {
    if (!ctx) return;
    make_current(bootstrap.data(), 1, 1);
    dynamic.release();
    globe.release();
    patch_gpu.release();
    for (auto& [n, g] : bases) g.release();
    if (sky_vbo) glDeleteBuffers(1, &sky_vbo);
    if (noise_tex) glDeleteTextures(1, &noise_tex);
    if (vao) glDeleteVertexArrays(1, &vao);
    glDeleteProgram(sky.id);
    glDeleteProgram(lit.id);
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx);
  }

  // A tileable value-noise tile: smoothed lattice values at three frequencies, summed.
  void make_noise_texture() {
    constexpr int kN = 256;
    std::vector<double> acc(kN * kN, 0.0);
    std::uint32_t seed = 0x4D415253u;
    const auto rnd = [&seed] {
      seed = seed * 1664525u + 1013904223u;
      return static_cast<double>(seed >> 8) / 16777216.0;
    };
    for (int cells : {8, 32, 128}) {
      std::vector<double> lattice(static_cast<std::size_t>(cells * cells));
      for (double& v : lattice) v = rnd();
      const double amp = cells == 8 ? 0.5 : cells == 32 ? 0.3 : 0.2;
      for (int y = 0; y < kN; ++y)
        for (int x = 0; x < kN; ++x) {
          const double fx = static_cast<double>(x) * cells / kN,
                       fy = static_cast<double>(y) * cells / kN;
          const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
          double tx = fx - ix, ty = fy - iy;
          tx = tx * tx * (3 - 2 * tx);
          ty = ty * ty * (3 - 2 * ty);
          const auto L = [&](int i, int j) {
            return lattice[static_cast<std::size_t>(((j + cells) % cells) * cells +
                                                    (i + cells) % cells)];
          };
          const double v = (1 - ty) * ((1 - tx) * L(ix, iy) + tx * L(ix + 1, iy)) +
                           ty * ((1 - tx) * L(ix, iy + 1) + tx * L(ix + 1, iy + 1));
          acc[static_cast<std::size_t>(y * kN + x)] += amp * v;
        }
    }
    std::vector<std::uint8_t> texels(acc.size());
    for (std::size_t i = 0; i < acc.size(); ++i)
      texels[i] = static_cast<std::uint8_t>(std::clamp(acc[i] * 255.0, 0.0, 255.0));
    glGenTextures(1, &noise_tex);
    glBindTexture(GL_TEXTURE_2D, noise_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, core ? GL_R8 : GL_LUMINANCE, kN, kN, 0,
                 core ? GL_RED : GL_LUMINANCE, GL_UNSIGNED_BYTE, texels.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }

  void make_current(std::uint8_t* buffer, int w, int h) {
    if (!OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, w, h))
      throw RenderError("OSMesa could not bind a " + std::to_string(w) + "x" + std::to_string(h) +
                        " buffer");
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // first row on top, as PNG wants it
  }

  void bind_vertex_layout() {
    constexpr auto stride = static_cast<GLsizei>(sizeof(MeshVertex));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, p)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, n)));
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, c)));
  }

  void draw(GpuMesh& g, GLenum mode, const Mat4f& model) {
    if (g.count == 0) return;
    glUniformMatrix4fv(lit.loc("u_model"), 1, GL_FALSE, model.data());
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    bind_vertex_layout();
    glDrawElements(mode, g.count, GL_UNSIGNED_INT, nullptr);
  }

  void draw_dynamic(const Mesh& m, GLenum mode, const Mat4f& model) {
    if (m.empty()) return;
    dynamic.upload(m, GL_STREAM_DRAW);
    draw(dynamic, mode, model);
  }

  Image render(const SceneSnapshot& scene, const CameraRequest& req, int width, int height,
               bool hud);
};

Image Renderer::Impl::render(const SceneSnapshot& scene, const CameraRequest& req, int width,
                             int height, bool hud) {
  if (width < 1 || height < 1 || width > kMaxImageWidth || height > kMaxImageHeight)
    throw RenderError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is out of range: 1x1 up to " + std::to_string(kMaxImageWidth) + "x" +
                      std::to_string(kMaxImageHeight));
  const CameraPose pose = resolve_camera(scene, req);
  const Vec3& eye = pose.eye_P;

  const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
  if (frame_w != width || frame_h != height) {
    frame.assign(bytes, 0);
    frame_w = width;
    frame_h = height;
  }
  make_current(frame.data(), width, height);
  glViewport(0, 0, width, height);
  glClearColor(0.f, 0.f, 0.f, 1.f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);

  // Camera: view rotation from P, perspective with an infinite far plane (depth is logarithmic,
  // written by the fragment shader, so the projection's z only clips at the near plane).
  const Vec3 f = (pose.look_at_P - eye).normalized();
  Vec3 s = f.cross(pose.up_P);
  if (s.norm() < 1e-9) s = f.cross(std::abs(f.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX());
  s.normalize();
  const Vec3 u = s.cross(f);
  Mat3 V;
  V.row(0) = s;
  V.row(1) = u;
  V.row(2) = -f;
  const double aspect = static_cast<double>(width) / height;
  const double t = std::tan(0.5 * pose.fov_y_rad);
  Mat4f P = Mat4f::Zero();
  P(0, 0) = static_cast<float>(1.0 / (t * aspect));
  P(1, 1) = static_cast<float>(1.0 / t);
  P(2, 2) = -1.f;
  P(2, 3) = static_cast<float>(-2.0 * kNearM);
  P(3, 2) = -1.f;
  Mat4f view = Mat4f::Identity();
  view.topLeftCorner<3, 3>() = V.cast<float>();
  const Mat4f vp = P * view;
  const Vec3f sun = to_f(scene.sun_P);
  const Vec3f cam = to_f(eye);

  glUseProgram(lit.id);
  glUniformMatrix4fv(lit.loc("u_vp"), 1, GL_FALSE, vp.data());
  glUniform3f(lit.loc("u_cam"), cam.x(), cam.y(), cam.z());
  glUniform3f(lit.loc("u_sun"), sun.x(), sun.y(), sun.z());
  glUniform1f(lit.loc("u_fc"), static_cast<float>(2.0 / std::log2(kFarM + 1.0)));
  glUniform1i(lit.loc("u_mode"), 0);
  glUniform1f(lit.loc("u_bounce"), 0.f);
  glUniform1f(lit.loc("u_detail"), 0.f);
  glUniform2f(lit.loc("u_noise_off"), 0.f, 0.f);
  glUniform1i(lit.loc("u_noise"), 0);
  glUniform2f(lit.loc("u_depth_range"), 0.f, 0.5f);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, noise_tex);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);

  const double eye_agl = eye.norm() - mars::kReferenceRadiusM - mars::terrain_elevation_m(eye);
  if (eye_agl > kGlobeAboveAglM) {
    if (!globe_ready) {
      globe.upload(build_globe(kGlobeRows), GL_STATIC_DRAW);
      globe_ready = true;
    }
    // Behind everything else in depth: the finer patch and the vessels must never lose a depth
    // test to the coarse globe, and the sky fills only what the globe leaves.
    glUniform2f(lit.loc("u_depth_range"), 0.5f, 0.999f);
    draw(globe, GL_TRIANGLES, model_matrix(Mat3::Identity(), Vec3::Zero(), eye));
    glUniform2f(lit.loc("u_depth_range"), 0.f, 0.5f);
  }
  if (eye_agl < kPatchBelowAglM) {
    const TerrainKey key = terrain_key(eye);
    if (!patch || !(patch->key == key)) {
      patch = build_terrain_patch(key);
      patch_gpu.upload(patch->mesh, GL_STATIC_DRAW);
    }
    // Texture coordinates along the patch's north and east, continued across patches by the
    // anchor's own coordinates (modulo the largest texture period).
    const Mat3 H = mars::R_PH(std::atan2(patch->anchor_P.y(), patch->anchor_P.x()),
                              std::asin(patch->anchor_P.normalized().z()));
    const Vec3f tn = to_f(H.col(0)), te = to_f(H.col(1));
    const double lat_m = std::asin(patch->anchor_P.normalized().z()) * mars::kReferenceRadiusM;
    const double lon_m = std::atan2(patch->anchor_P.y(), patch->anchor_P.x()) *
                         mars::kReferenceRadiusM * std::cos(lat_m / mars::kReferenceRadiusM);
    glUniform1f(lit.loc("u_detail"), 1.f);
    glUniform3f(lit.loc("u_tan_n"), tn.x(), tn.y(), tn.z());
    glUniform3f(lit.loc("u_tan_e"), te.x(), te.y(), te.z());
    glUniform2f(lit.loc("u_noise_off"), static_cast<float>(std::fmod(lat_m, 21000.0)),
                static_cast<float>(std::fmod(lon_m, 21000.0)));
    draw(patch_gpu, GL_TRIANGLES, model_matrix(Mat3::Identity(), patch->anchor_P, eye));
    glUniform1f(lit.loc("u_detail"), 0.f);
  }

  // Base structures, when near enough to matter.
  for (const BaseSnapshot& b : scene.bases) {
    if ((b.r_P - eye).norm() > 200e3) continue;
    GpuMesh& g = bases[b.name];
    if (g.count == 0) {
      Mesh m;
      build_base_mesh(b, m);
      g.upload(m, GL_STATIC_DRAW);
    }
    draw(g, GL_TRIANGLES, model_matrix(site_frame(b.lon_rad, b.lat_rad), b.r_P, eye));
  }

  // Vessels: lit parts and lines now, glow after every solid surface is in the depth buffer.
  const double focal_px = 0.5 * height / t;
  struct Marker {
    Vec3 p;
    std::string name;
  };
  std::vector<Marker> markers;
  std::vector<std::pair<Mesh, Mat4f>> glows;
  glUniform1f(lit.loc("u_bounce"), 1.f);
  for (const VesselSnapshot& v : scene.vessels) {
    const double radius = vessel_radius(v);
    const double dist = (v.r_P - eye).norm();
    if (radius / std::max(dist, 1e-3) * focal_px < 2.5) {
      markers.push_back({v.r_P, v.name});
      if (radius / std::max(dist, 1e-3) * focal_px < 0.3) continue;
    }
    scratch.clear();
    build_vessel_mesh(v, scratch);
    const Mat4f model = model_matrix(v.q_PB.toRotationMatrix(), v.r_P, eye);
    draw_dynamic(scratch.solid, GL_TRIANGLES, model);
    glUniform1i(lit.loc("u_mode"), 2);
    draw_dynamic(scratch.lines, GL_LINES, model);
    glUniform1i(lit.loc("u_mode"), 0);
    if (!scratch.glow.empty()) glows.emplace_back(scratch.glow, model);
  }
  // Sky, where no solid surface was drawn (depth still at its cleared 1.0).
  glDepthMask(GL_FALSE);
  glUseProgram(sky.id);
  const Mat3f cam_rot = V.transpose().cast<float>();
  glUniformMatrix3fv(sky.loc("u_cam_rot"), 1, GL_FALSE, cam_rot.data());
  glUniform2f(sky.loc("u_tan"), static_cast<float>(t * aspect), static_cast<float>(t));
  glUniform3f(sky.loc("u_cam"), cam.x(), cam.y(), cam.z());
  glUniform3f(sky.loc("u_sun"), sun.x(), sun.y(), sun.z());
  glBindBuffer(GL_ARRAY_BUFFER, sky_vbo);
  glEnableVertexAttribArray(0);
  glDisableVertexAttribArray(1);
  glDisableVertexAttribArray(2);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glUseProgram(lit.id);
  if (!glows.empty()) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glDepthMask(GL_FALSE);
    glUniform1i(lit.loc("u_mode"), 1);
    for (const auto& [m, model] : glows) draw_dynamic(m, GL_TRIANGLES, model);
    glUniform1i(lit.loc("u_mode"), 0);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glFinish();
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "GL error 0x%04x while drawing", err);
    throw RenderError(buf);
  }
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.assign(frame.begin(), frame.end());

  // Overlay: markers for what is too small to see, then the HUD.
  const int scale = width >= 1280 ? 2 : 1;
  for (const Marker& m : markers) {
    const Vec3 rel = V * (m.p - eye);
    if (rel.z() >= -1.0) continue;
    // Hidden behind the planet?
    const Vec3 d = (m.p - eye).normalized();
    const double b = eye.dot(d);
    const double c = eye.squaredNorm() - std::pow(mars::kReferenceRadiusM - 8000.0, 2);
    const double disc = b * b - c;
    if (disc > 0.0 && -b - std::sqrt(disc) > 0.0 && -b - std::sqrt(disc) < (m.p - eye).norm())
      continue;
    const int px = static_cast<int>(std::lround(0.5 * width + rel.x() / -rel.z() * focal_px));
    const int py = static_cast<int>(std::lround(0.5 * height - rel.y() / -rel.z() * focal_px));
    if (px < 0 || py < 0 || px >= width || py >= height) continue;
    draw_marker(img, px, py, 4 * scale, {255, 240, 120});
    draw_text(img, m.name, px + 7 * scale, py - 3 * scale, scale, {255, 240, 120});
  }
  if (hud) {
    const VesselSnapshot* v = req.vessel.empty() ? nullptr : scene.find(req.vessel);
    std::string text;
    char line[256];
    std::snprintf(line, sizeof line, "MET %.1f s  MJD %.5f  camera %s", scene.t_s, scene.mjd,
                  std::string(to_string(req.mode)).c_str());
    text = line;
    if (v) {
      std::snprintf(line, sizeof line, "\n%s (%s) %s  alt %.2f km  agl %.2f km  v %.1f m/s",
                    v->name.c_str(), v->class_name.c_str(),
                    std::string(to_string(v->status)).c_str(), v->geo.alt_m / 1000.0,
                    v->agl_m / 1000.0, v->v_ground_P.norm());
      text += line;
      if (!v->hud_text.empty()) text += "\n\n" + v->hud_text;
    }
    draw_text_panel(img, text, 4 * scale, 4 * scale, scale, {120, 255, 140});
  }
  return img;
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

Image Renderer::render(const SceneSnapshot& scene, const CameraRequest& camera, int width,
                       int height, bool draw_hud) {
  return impl_->render(scene, camera, width, height, draw_hud);
}

const std::string& Renderer::profile() const {
  return impl_->profile;
}
const std::string& Renderer::gl_description() const {
  return impl_->description;
}

void Renderer::clear_caches() {
  impl_->make_current(impl_->bootstrap.data(), 1, 1);
  impl_->patch.reset();
  impl_->patch_gpu.release();
  impl_->globe.release();
  impl_->globe_ready = false;
}

}  // namespace drm1::render

// LeakSanitizer (sanitizer builds): Mesa (OSMesa, gallium, llvmpipe) and LLVM keep allocations
// until exit. Every program that draws links this file, so each gets these suppressions; only
// those libraries are named, so leaks in our code still fail.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n"
         "leak:libgallium\n"
         "leak:libLLVM\n"
         "leak:libglapi.so\n";
}
