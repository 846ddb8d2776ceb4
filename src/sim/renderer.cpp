#include "mop/sim/renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <unordered_map>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::sim {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_part_to_cam;
uniform mat3 u_normal_to_cam;
uniform mat4 u_proj;
out vec3 v_pos_cam;
out vec3 v_nrm_cam;
out vec3 v_pos_part;
out vec3 v_nrm_part;
out vec2 v_uv;
void main() {
  vec4 pc = u_part_to_cam * vec4(a_pos, 1.0);
  v_pos_cam = pc.xyz;
  v_nrm_cam = u_normal_to_cam * a_nrm;
  v_pos_part = a_pos;
  v_nrm_part = a_nrm;
  v_uv = a_uv;
  gl_Position = u_proj * pc;
}
)";

// The fragment shader is compiled in variants (macros set by Renderer::Impl::program):
// OUT_COLOR/OUT_DEPTH/OUT_ID/OUT_SURFACE — a pass computes only what it writes (the
// time-of-flight pass needs no lighting, colour passes no surface attributes); HAS_TEXTURE,
// NUM_MARKERS and NUM_LIGHTS with LIGHT_IS_POINT — constant loop counts and light types, so the
// loops unroll and no per-fragment work is spent on loop control or on the light type (llvmpipe
// runs dynamic loops over uniforms several times slower). Every variant evaluates the same
// expressions in the same order for the outputs it has, so its pixels equal those of a shader
// with uniform loop counts.
const char* kFragmentShader = R"(
in vec3 v_pos_cam;
in vec3 v_nrm_cam;
in vec3 v_pos_part;
in vec3 v_nrm_part;
in vec2 v_uv;
#if OUT_COLOR
layout(location = 0) out vec4 o_color;
#endif
#if OUT_DEPTH
layout(location = 1) out float o_depth;
#endif
#if OUT_ID
layout(location = 2) out int o_id;
#endif
#if OUT_SURFACE
layout(location = 3) out vec4 o_surface;
#endif
uniform vec3 u_diffuse;
uniform vec3 u_specular;
uniform float u_shininess;
uniform float u_opacity;
uniform float u_tof_reflectance;
uniform float u_tof_specularity;
uniform sampler2D u_texture;
uniform vec4 u_light_vec[4];
uniform vec3 u_light_color[4];
uniform vec3 u_ambient;
uniform vec4 u_marker_pos[8];
uniform vec4 u_marker_nrm[8];
uniform vec4 u_marker_dir[8];
uniform vec3 u_marker_color[8];
uniform int u_id;
void main() {
#if OUT_COLOR || OUT_SURFACE
  vec3 n = normalize(v_nrm_cam);
  vec3 v = normalize(-v_pos_cam);
  if (dot(n, v) < 0.0) n = -n;  // two-sided lighting
#endif
#if OUT_COLOR || OUT_SURFACE
  vec3 base = u_diffuse;
#if HAS_TEXTURE
  base *= texture(u_texture, v_uv).rgb;
#endif
#if NUM_MARKERS > 0
  {
    vec3 np = normalize(v_nrm_part);
    for (int i = 0; i < NUM_MARKERS; ++i) {
      vec3 d = v_pos_part - u_marker_pos[i].xyz;
      vec3 mn = u_marker_nrm[i].xyz;
      float h = dot(d, mn);
      vec3 t = d - h * mn;
      bool tape = u_marker_dir[i].w > 0.5;
      float reach = tape ? max(u_marker_pos[i].w, u_marker_nrm[i].w) : u_marker_pos[i].w;
      if (abs(h) > 0.5 * reach + 0.001 || dot(np, mn) < 0.5) continue;
      bool inside;
      if (tape) {
        vec3 dir = u_marker_dir[i].xyz;
        inside = abs(dot(t, dir)) <= u_marker_pos[i].w && abs(dot(t, cross(mn, dir))) <= u_marker_nrm[i].w;
      } else {
        inside = length(t) <= u_marker_pos[i].w;
      }
      if (inside) base = u_marker_color[i];
    }
  }
#endif
#endif
#if OUT_COLOR
  vec3 c = u_ambient * base;
#if NUM_LIGHTS > 0
  const bool kPointLight[NUM_LIGHTS] = bool[NUM_LIGHTS](LIGHT_IS_POINT);
  for (int i = 0; i < NUM_LIGHTS; ++i) {
    vec3 l = kPointLight[i] ? normalize(u_light_vec[i].xyz - v_pos_cam) : u_light_vec[i].xyz;
    float ndl = dot(n, l);
    if (ndl <= 0.0) continue;
    vec3 hv = normalize(l + v);
    c += u_light_color[i] * (base * ndl + u_specular * pow(max(dot(n, hv), 0.0), u_shininess));
  }
#endif
  o_color = vec4(clamp(c, 0.0, 1.0), u_opacity);
#endif
#if OUT_DEPTH
  o_depth = v_pos_cam.z;
#endif
#if OUT_ID
  o_id = u_id;
#endif
#if OUT_SURFACE
  float ir = u_tof_reflectance >= 0.0 ? u_tof_reflectance : dot(base, vec3(0.299, 0.587, 0.114));
  o_surface = vec4(ir, abs(dot(n, v)), u_tof_specularity, u_opacity);
#endif
}
)";

const char* kBackgroundVertexShader = R"(#version 330 core
out vec2 v_uv;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  v_uv = vec2((p.x + 1.0) * 0.5, (p.y + 1.0) * 0.5);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* kBackgroundFragmentShader = R"(#version 330 core
in vec2 v_uv;
layout(location = 0) out vec4 o_color;
uniform sampler2D u_texture;
void main() { o_color = vec4(texture(u_texture, v_uv).rgb, 1.0); }
)";

std::string eglErrorString(EGLint e) {
  std::ostringstream s;
  s << "EGL error 0x" << std::hex << e;
  return s.str();
}

// A failed compile or link: OpenGL's log of `object` in an UnavailableError, the object deleted.
template <typename GetLog, typename Delete>
void requireGlStatus(GLint ok, GLuint object, GetLog get_log, Delete remove, const char* what) {
  if (ok) return;
  char log[4096];
  get_log(object, sizeof log, nullptr, log);
  remove(object);
  throw UnavailableError(std::string(what) + log);
}

GLuint compileShader(GLenum type, const char* src, const std::string& prefix = "") {
  GLuint s = glCreateShader(type);
  const std::string head = "#version 330 core\n" + prefix;
  const bool has_version = std::strncmp(src, "#version", 8) == 0;
  const char* srcs[2] = {head.c_str(), src};
  if (has_version)
    glShaderSource(s, 1, &src, nullptr);
  else
    glShaderSource(s, 2, srcs, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  requireGlStatus(ok, s, glGetShaderInfoLog, glDeleteShader, "OpenGL shader compilation failed: ");
  return s;
}

GLuint linkProgram(const char* vs, const char* fs, const std::string& fs_prefix = "") {
  GLuint v = compileShader(GL_VERTEX_SHADER, vs),
         f = compileShader(GL_FRAGMENT_SHADER, fs, fs_prefix);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  requireGlStatus(ok, p, glGetProgramInfoLog, glDeleteProgram, "OpenGL program link failed: ");
  return p;
}

//! One variant of the scene shader (see kFragmentShader) with its uniform locations.
struct ShadingProgram {
  GLuint prog = 0;
  GLint u_part_to_cam, u_normal_to_cam, u_proj, u_diffuse, u_specular, u_shininess, u_opacity,
      u_tof_reflectance, u_tof_specularity, u_texture, u_light_vec, u_light_color, u_ambient,
      u_marker_pos, u_marker_nrm, u_marker_dir, u_marker_color, u_id;
  std::uint64_t frame = 0;  // last frame whose per-frame uniforms were set
};

struct GpuMesh {
  std::weak_ptr<const Mesh> owner;
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
};

struct GpuTexture {
  std::weak_ptr<const Texture> owner;
  GLuint tex = 0;
};

// Distortion resampling: output pixel -> source pixel in an enlarged ideal (undistorted) view.
struct DistortionMap {
  Intrinsics k;
  Distortion d;
  Intrinsics ideal;          // enlarged canvas
  cv::Mat map_x, map_y;      // CV_32FC1, source coordinates for cv::remap
  std::vector<int> nearest;  // source index per output pixel, -1 outside
};

bool sameIntrinsics(const Intrinsics& a, const Intrinsics& b) { return a == b; }
bool sameDistortion(const Distortion& a, const Distortion& b) {
  return a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 && a.p2 == b.p2 && a.k3 == b.k3;
}

}  // namespace

Eigen::Matrix4d projectionMatrix(const Intrinsics& k, double n, double f) {
  const double W = k.width, H = k.height;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  // x_ndc = (2u + 1) / W - 1 with u = fx x / z + cx, so pixel centre u lands on window
  // pixel u's centre; likewise rows (no y flip: window row v is image row v from the top).
  P(0, 0) = 2.0 * k.fx / W;
  P(0, 2) = (2.0 * k.cx + 1.0) / W - 1.0;
  P(1, 1) = 2.0 * k.fy / H;
  P(1, 2) = (2.0 * k.cy + 1.0) / H - 1.0;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

void RendererOptions::validate() const {
  requireField(device >= -1, "RendererOptions.device", device,
               "must be -1 (auto) or a device index");
  requireField(near_m > 0, "RendererOptions.near_m", near_m, "must be > 0");
  requireField(far_m > near_m, "RendererOptions.far_m", far_m, "must be > near_m");
}

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const auto& o : objects)
    if (o.model) n += o.model->triangleCount();
  return n;
}

struct Renderer::Impl {
  RendererOptions opt;
  EGLDisplay dpy = EGL_NO_DISPLAY;
  EGLContext ctx = EGL_NO_CONTEXT;
  std::string desc;
  std::map<std::string, ShadingProgram> programs;  // by variant macros, compiled on first use
  std::uint64_t frame = 0;                         // render passes so far
  GLuint bg_prog = 0, bg_vao = 0, bg_tex = 0;
  GLuint fbo = 0, rb_depth = 0, att[4] = {0, 0, 0, 0};
  int fb_w = 0, fb_h = 0;
  std::unordered_map<const Mesh*, GpuMesh> meshes;
  std::unordered_map<const Texture*, GpuTexture> textures;
  std::vector<std::unique_ptr<DistortionMap>> dmaps;  // a few cameras (stereo pair, ToF)
  GLint u_bg_texture = -1;
  cv::Mat bgra;  // colour read-back buffer, reused between frames

  void makeCurrent() {
    if (eglGetCurrentContext() != ctx && !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
      throw UnavailableError("Renderer: eglMakeCurrent failed (" + eglErrorString(eglGetError()) +
                             "); a Renderer may only be used by one thread at a time");
  }

  bool tryDisplay(EGLDisplay d, std::string& why) {
    if (d == EGL_NO_DISPLAY) {
      why = "no display";
      return false;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) {
      why = "eglInitialize failed (" + eglErrorString(eglGetError()) + ")";
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      why = "no desktop OpenGL API";
      return false;
    }
    const char* ext = eglQueryString(d, EGL_EXTENSIONS);
    const std::string exts = ext ? ext : "";
    EGLConfig cfg = nullptr;
    if (exts.find("EGL_KHR_no_config_context") == std::string::npos &&
        exts.find("EGL_MESA_configless_context") == std::string::npos) {
      const EGLint attrs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(d, attrs, &cfg, 1, &n) || n < 1) {
        why = "no OpenGL-capable EGL config";
        return false;
      }
    }
    const EGLint cattrs[] = {EGL_CONTEXT_MAJOR_VERSION,
                             3,
                             EGL_CONTEXT_MINOR_VERSION,
                             3,
                             EGL_CONTEXT_OPENGL_PROFILE_MASK,
                             EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                             EGL_NONE};
    EGLContext c = eglCreateContext(d, cfg, EGL_NO_CONTEXT, cattrs);
    if (c == EGL_NO_CONTEXT) {
      why = "cannot create an OpenGL 3.3 core context (" + eglErrorString(eglGetError()) + ")";
      return false;
    }
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
      why = "surfaceless eglMakeCurrent failed (" + eglErrorString(eglGetError()) + ")";
      eglDestroyContext(d, c);
      return false;
    }
    dpy = d;
    ctx = c;
    return true;
  }

  void createContext() {
    std::vector<std::string> tried;
    auto queryDevices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (queryDevices && getPlatformDisplay) {
      EGLDeviceEXT devs[16];
      EGLint n = 0;
      if (!queryDevices(16, devs, &n)) n = 0;
      if (opt.device >= 0 && opt.device >= n)
        throw UnavailableError("Renderer: EGL device " + std::to_string(opt.device) +
                               " requested but " + std::to_string(n) + " EGL device(s) found");
      for (EGLint i = 0; i < n; ++i) {
        if (opt.device >= 0 && i != opt.device) continue;
        std::string why;
        if (tryDisplay(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devs[i], nullptr), why)) return;
        tried.push_back("device " + std::to_string(i) + ": " + why);
      }
      if (n == 0) tried.push_back("EGL_EXT_platform_device: no devices");
    } else {
      tried.push_back("EGL_EXT_platform_device not supported");
    }
    if (opt.device < 0 && getPlatformDisplay) {
      std::string why;
      if (tryDisplay(
              getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), why))
        return;
      tried.push_back("surfaceless platform: " + why);
    }
    std::string msg = "Renderer: no usable EGL device for offscreen OpenGL rendering (tried: ";
    for (std::size_t i = 0; i < tried.size(); ++i) msg += (i ? "; " : "") + tried[i];
    msg += "). Install Mesa's EGL driver (libegl-mesa0, libgl1-mesa-dri) or a GPU driver.";
    throw UnavailableError(msg);
  }

  void init() {
    createContext();
    std::ostringstream d;
    d << "OpenGL " << reinterpret_cast<const char*>(glGetString(GL_VERSION)) << " / "
      << reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    desc = d.str();
    program(
        variantDefines(RenderOutputs{}, "", false, 0));  // fails early when GLSL does not compile
    bg_prog = linkProgram(kBackgroundVertexShader, kBackgroundFragmentShader);
    u_bg_texture = glGetUniformLocation(bg_prog, "u_texture");
    glGenVertexArrays(1, &bg_vao);
    glGenTextures(1, &bg_tex);
    glGenFramebuffers(1, &fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  }

  //! The macros of one shader variant; `light_types` holds one 'P' (point) or 'D' per light.
  static std::string variantDefines(const RenderOutputs& out, const std::string& light_types,
                                    bool texture, int markers) {
    std::string d;
    d += std::string("#define OUT_COLOR ") + (out.color ? "1" : "0") + "\n";
    d += std::string("#define OUT_DEPTH ") + (out.depth ? "1" : "0") + "\n";
    d += std::string("#define OUT_ID ") + (out.object_id ? "1" : "0") + "\n";
    d += std::string("#define OUT_SURFACE ") + (out.surface ? "1" : "0") + "\n";
    d += std::string("#define HAS_TEXTURE ") + (texture ? "1" : "0") + "\n";
    d += "#define NUM_MARKERS " + std::to_string(markers) + "\n";
    d += "#define NUM_LIGHTS " + std::to_string(light_types.size()) + "\n";
    d += "#define LIGHT_IS_POINT ";
    for (std::size_t i = 0; i < light_types.size(); ++i)
      d += std::string(i ? ", " : "") + (light_types[i] == 'P' ? "true" : "false");
    d += "\n";
    return d;
  }

  ShadingProgram& program(const std::string& defs) {
    ShadingProgram& p = programs[defs];
    if (p.prog) return p;
    p.prog = linkProgram(kVertexShader, kFragmentShader, defs);
    auto loc = [&](const char* name) { return glGetUniformLocation(p.prog, name); };
    p.u_part_to_cam = loc("u_part_to_cam");
    p.u_normal_to_cam = loc("u_normal_to_cam");
    p.u_proj = loc("u_proj");
    p.u_diffuse = loc("u_diffuse");
    p.u_specular = loc("u_specular");
    p.u_shininess = loc("u_shininess");
    p.u_opacity = loc("u_opacity");
    p.u_tof_reflectance = loc("u_tof_reflectance");
    p.u_tof_specularity = loc("u_tof_specularity");
    p.u_texture = loc("u_texture");
    p.u_light_vec = loc("u_light_vec");
    p.u_light_color = loc("u_light_color");
    p.u_ambient = loc("u_ambient");
    p.u_marker_pos = loc("u_marker_pos");
    p.u_marker_nrm = loc("u_marker_nrm");
    p.u_marker_dir = loc("u_marker_dir");
    p.u_marker_color = loc("u_marker_color");
    p.u_id = loc("u_id");
    return p;
  }

  void destroy() {
    if (ctx == EGL_NO_CONTEXT) return;
    if (eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      for (auto& [k, m] : meshes) {
        glDeleteVertexArrays(1, &m.vao);
        glDeleteBuffers(1, &m.vbo);
        glDeleteBuffers(1, &m.ebo);
      }
      for (auto& [k, t] : textures) glDeleteTextures(1, &t.tex);
      glDeleteTextures(4, att);
      glDeleteRenderbuffers(1, &rb_depth);
      glDeleteFramebuffers(1, &fbo);
      glDeleteTextures(1, &bg_tex);
      glDeleteVertexArrays(1, &bg_vao);
      for (auto& [k, p] : programs)
        if (p.prog) glDeleteProgram(p.prog);
      glDeleteProgram(bg_prog);
      eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    // The display is shared by every Renderer of the process, so it is not terminated here.
    eglDestroyContext(dpy, ctx);
    ctx = EGL_NO_CONTEXT;
  }

  void ensureFramebuffer(int w, int h) {
    if (w == fb_w && h == fb_h) return;
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (w > max_size || h > max_size)
      throw InvalidArgument("Renderer: image size " + std::to_string(w) + "x" + std::to_string(h) +
                            " exceeds the OpenGL limit " + std::to_string(max_size));
    if (att[0]) glDeleteTextures(4, att);
    if (rb_depth) glDeleteRenderbuffers(1, &rb_depth);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenTextures(4, att);
    const GLenum internal[4] = {GL_RGBA8, GL_R32F, GL_R32I, GL_RGBA16F};
    const GLenum format[4] = {GL_RGBA, GL_RED, GL_RED_INTEGER, GL_RGBA};
    const GLenum type[4] = {GL_UNSIGNED_BYTE, GL_FLOAT, GL_INT, GL_FLOAT};
    for (int i = 0; i < 4; ++i) {
      glBindTexture(GL_TEXTURE_2D, att[i]);
      glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal[i]), w, h, 0, format[i], type[i],
                   nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_TEXTURE_2D, att[i], 0);
    }
    glGenRenderbuffers(1, &rb_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, rb_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw UnavailableError("Renderer: offscreen framebuffer incomplete (status " +
                             std::to_string(status) + ")");
    fb_w = w;
    fb_h = h;
  }

  const GpuMesh& gpuMesh(const std::shared_ptr<const Mesh>& mesh) {
    auto it = meshes.find(mesh.get());
    if (it != meshes.end()) {
      if (!it->second.owner.expired()) return it->second;
      glDeleteVertexArrays(1, &it->second.vao);
      glDeleteBuffers(1, &it->second.vbo);
      glDeleteBuffers(1, &it->second.ebo);
      meshes.erase(it);
    }
    mesh->validate("Renderer: mesh");
    GpuMesh g;
    g.owner = mesh;
    const std::size_t n = mesh->positions.size();
    std::vector<float> interleaved(n * 8);
    for (std::size_t i = 0; i < n; ++i) {
      float* v = &interleaved[i * 8];
      for (int k = 0; k < 3; ++k) v[k] = mesh->positions[i][k];
      for (int k = 0; k < 3; ++k) v[3 + k] = mesh->normals[i][k];
      v[6] = mesh->uvs[i][0];
      v[7] = mesh->uvs[i][1];
    }
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                 interleaved.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &g.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh->indices.size() * sizeof(std::uint32_t)),
                 mesh->indices.data(), GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(6 * sizeof(float)));
    glBindVertexArray(0);
    g.count = static_cast<GLsizei>(mesh->indices.size());
    return meshes[mesh.get()] = g;
  }

  static void uploadImage(const cv::Mat& bgr, const std::string& what) {
    if (bgr.empty() || bgr.type() != CV_8UC3)
      throw DataError(what + ": texture image must be a non-empty CV_8UC3 image");
    cv::Mat c = bgr.isContinuous() ? bgr : bgr.clone();
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, c.cols, c.rows, 0, GL_BGR, GL_UNSIGNED_BYTE, c.data);
  }

  GLuint gpuTexture(const std::shared_ptr<const Texture>& tex) {
    auto it = textures.find(tex.get());
    if (it != textures.end()) {
      if (!it->second.owner.expired()) return it->second.tex;
      glDeleteTextures(1, &it->second.tex);
      textures.erase(it);
    }
    GpuTexture g;
    g.owner = tex;
    glGenTextures(1, &g.tex);
    glBindTexture(GL_TEXTURE_2D, g.tex);
    uploadImage(tex->image, "Renderer");
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const GLint wrap = tex->repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
    textures[tex.get()] = g;
    return g.tex;
  }

  void pruneCaches() {
    for (auto it = meshes.begin(); it != meshes.end();) {
      if (it->second.owner.expired()) {
        glDeleteVertexArrays(1, &it->second.vao);
        glDeleteBuffers(1, &it->second.vbo);
        glDeleteBuffers(1, &it->second.ebo);
        it = meshes.erase(it);
      } else {
        ++it;
      }
    }
    for (auto it = textures.begin(); it != textures.end();) {
      if (it->second.owner.expired()) {
        glDeleteTextures(1, &it->second.tex);
        it = textures.erase(it);
      } else {
        ++it;
      }
    }
  }

  const DistortionMap& distortionMap(const Intrinsics& k, const Distortion& d) {
    for (const auto& m : dmaps)
      if (sameIntrinsics(m->k, k) && sameDistortion(m->d, d)) return *m;
    auto m = std::make_unique<DistortionMap>();
    m->k = k;
    m->d = d;
    const int W = k.width, H = k.height;
    cv::Mat sx(H, W, CV_32FC1), sy(H, W, CV_32FC1);
    double minx = 0, maxx = W - 1, miny = 0, maxy = H - 1;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const Eigen::Vector2d xd((u - k.cx) / k.fx, (v - k.cy) / k.fy);
        const Eigen::Vector2d xn = d.undistort(xd);
        const double us = k.fx * xn.x() + k.cx, vs = k.fy * xn.y() + k.cy;
        sx.at<float>(v, u) = static_cast<float>(us);
        sy.at<float>(v, u) = static_cast<float>(vs);
        minx = std::min(minx, us);
        maxx = std::max(maxx, us);
        miny = std::min(miny, vs);
        maxy = std::max(maxy, vs);
      }
    // Enlarged ideal canvas covering every source position (capped at 2x the image size).
    const int ml = std::min(W, static_cast<int>(std::ceil(-minx)) + 1);
    const int mr = std::min(W, static_cast<int>(std::ceil(maxx - (W - 1))) + 1);
    const int mt = std::min(H, static_cast<int>(std::ceil(-miny)) + 1);
    const int mb = std::min(H, static_cast<int>(std::ceil(maxy - (H - 1))) + 1);
    m->ideal = k;
    m->ideal.cx = k.cx + ml;
    m->ideal.cy = k.cy + mt;
    m->ideal.width = W + ml + mr;
    m->ideal.height = H + mt + mb;
    sx += static_cast<float>(ml);
    sy += static_cast<float>(mt);
    m->map_x = sx;
    m->map_y = sy;
    m->nearest.resize(static_cast<std::size_t>(W) * H);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const int iu = static_cast<int>(std::lround(sx.at<float>(v, u)));
        const int iv = static_cast<int>(std::lround(sy.at<float>(v, u)));
        const bool in = iu >= 0 && iv >= 0 && iu < m->ideal.width && iv < m->ideal.height;
        m->nearest[static_cast<std::size_t>(v) * W + u] = in ? iv * m->ideal.width + iu : -1;
      }
    if (dmaps.size() >= 6) dmaps.erase(dmaps.begin());
    dmaps.push_back(std::move(m));
    return *dmaps.back();
  }

  // One render pass of `scene` with the ideal pinhole `k` (renderIdeal), in its stages.
  struct Frame {  // per-pass uniforms
    Eigen::Matrix4f P;
    float lv[16] = {0}, lc[12] = {0};  // light vectors (w = 0 directional, 1 point) and colours
    std::string light_types;           // 'D' or 'P' per light: part of the program variant
    Eigen::Vector3f ambient;
    const RenderOutputs* out = nullptr;
    const ShadingProgram* current = nullptr;  // the program in use
  };
  struct Draw {
    const Part* part;
    Eigen::Matrix4f part_to_cam;
    Eigen::Matrix3f normal_to_cam;
    std::int32_t id;
    double z;
  };
  void clearTargets(const Scene& scene, const Intrinsics& k, const RenderOutputs& out);
  void drawBackgroundImage(const Scene& scene);
  Frame frameUniforms(const Scene& scene, const Intrinsics& k,
                      const Eigen::Isometry3d& T_world_in_camera, const RenderOutputs& out) const;
  const ShadingProgram& use(Frame& f, bool texture, int markers);
  void drawPart(Frame& f, const Draw& d);
  RenderResult readBack(const Intrinsics& k, const RenderOutputs& out);
  RenderResult renderIdeal(const Scene& scene, const Intrinsics& k,
                           const Eigen::Isometry3d& T_world_in_camera, const RenderOutputs& out);
};

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->opt = options;
  try {
    impl_->init();
  } catch (...) {
    impl_->destroy();
    throw;
  }
}

Renderer::~Renderer() {
  if (impl_) impl_->destroy();
}

std::string Renderer::description() const { return impl_->desc; }

void Renderer::Impl::clearTargets(const Scene& scene, const Intrinsics& k,
                                  const RenderOutputs& out) {
  ensureFramebuffer(k.width, k.height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, k.width, k.height);
  const GLenum all[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                         GL_COLOR_ATTACHMENT3};
  glDrawBuffers(4, all);
  const float bg[4] = {scene.background.color[0], scene.background.color[1],
                       scene.background.color[2], 1.0f};
  const float zero[4] = {0, 0, 0, 0};
  const GLint izero[4] = {0, 0, 0, 0};
  const float one = 1.0f;
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  // Only the attachments this pass writes and reads back are cleared.
  if (out.color) glClearBufferfv(GL_COLOR, 0, bg);
  if (out.depth) glClearBufferfv(GL_COLOR, 1, zero);
  if (out.object_id) glClearBufferiv(GL_COLOR, 2, izero);
  if (out.surface) glClearBufferfv(GL_COLOR, 3, zero);
  glClearBufferfv(GL_DEPTH, 0, &one);
}

void Renderer::Impl::drawBackgroundImage(const Scene& scene) {
  const GLenum only0[4] = {GL_COLOR_ATTACHMENT0, GL_NONE, GL_NONE, GL_NONE};
  glDrawBuffers(4, only0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram(bg_prog);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, bg_tex);
  // Texture row 0 (the image's top row) maps to window row 0, which is image row 0.
  uploadImage(scene.background.image, "Renderer: background");
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glUniform1i(u_bg_texture, 0);
  glBindVertexArray(bg_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

Renderer::Impl::Frame Renderer::Impl::frameUniforms(const Scene& scene, const Intrinsics& k,
                                                    const Eigen::Isometry3d& T_world_in_camera,
                                                    const RenderOutputs& out) const {
  Frame f;
  f.P = projectionMatrix(k, opt.near_m, opt.far_m).cast<float>();
  f.ambient = Eigen::Vector3f(scene.ambient[0], scene.ambient[1], scene.ambient[2]);
  f.out = &out;
  const int nl = std::min<int>(kMaxLights, static_cast<int>(scene.lights.size()));
  if (static_cast<int>(scene.lights.size()) > kMaxLights)
    throw InvalidArgument("Scene.lights: " + std::to_string(scene.lights.size()) +
                          " lights, at most " + std::to_string(kMaxLights));
  const Eigen::Matrix3d R = T_world_in_camera.linear();
  for (int i = 0; i < nl; ++i) {
    const Light& L = scene.lights[i];
    Eigen::Vector3d v;
    if (L.type == Light::Type::Directional) {
      v = -(R * L.vector).normalized();  // towards the light
      f.lv[4 * i + 3] = 0;
      f.light_types += 'D';
    } else {
      v = T_world_in_camera * L.vector;
      f.lv[4 * i + 3] = 1;
      f.light_types += 'P';
    }
    for (int c = 0; c < 3; ++c) {
      f.lv[4 * i + c] = static_cast<float>(v[c]);
      f.lc[3 * i + c] = L.color[c] * L.intensity;
    }
  }
  return f;
}

// The variant for a part (its texture and marker count); per-frame uniforms are set the first
// time a variant is used in this pass.
const ShadingProgram& Renderer::Impl::use(Frame& f, bool texture, int markers) {
  ShadingProgram& S = program(variantDefines(*f.out, f.light_types, texture, markers));
  if (&S != f.current) {
    glUseProgram(S.prog);
    f.current = &S;
  }
  if (S.frame != frame) {
    glUniformMatrix4fv(S.u_proj, 1, GL_FALSE, f.P.data());
    glUniform4fv(S.u_light_vec, kMaxLights, f.lv);
    glUniform3fv(S.u_light_color, kMaxLights, f.lc);
    glUniform3f(S.u_ambient, f.ambient[0], f.ambient[1], f.ambient[2]);
    glUniform1i(S.u_texture, 0);
    S.frame = frame;
  }
  return S;
}

void Renderer::Impl::drawPart(Frame& f, const Draw& d) {
  const Part& part = *d.part;
  const Material& m = part.material;
  const GpuMesh& g = gpuMesh(part.mesh);
  const int nm = static_cast<int>(part.markers.size());
  if (nm > kMaxMarkersPerPart)
    throw InvalidArgument("Part '" + part.name + "': " + std::to_string(nm) + " markers, at most " +
                          std::to_string(kMaxMarkersPerPart));
  const ShadingProgram& S = use(f, m.texture != nullptr, nm);
  glUniformMatrix4fv(S.u_part_to_cam, 1, GL_FALSE, d.part_to_cam.data());
  glUniformMatrix3fv(S.u_normal_to_cam, 1, GL_FALSE, d.normal_to_cam.data());
  glUniform3f(S.u_diffuse, m.diffuse[0], m.diffuse[1], m.diffuse[2]);
  glUniform3f(S.u_specular, m.specular[0], m.specular[1], m.specular[2]);
  glUniform1f(S.u_shininess, m.shininess);
  glUniform1f(S.u_opacity, m.opacity);
  glUniform1f(S.u_tof_reflectance, m.tof_reflectance);
  glUniform1f(S.u_tof_specularity, m.tof_specularity);
  glUniform1i(S.u_id, d.id);
  if (m.texture) glBindTexture(GL_TEXTURE_2D, gpuTexture(m.texture));
  float mp[32] = {0}, mn[32] = {0}, md[32] = {0}, mc[24] = {0};
  for (int i = 0; i < nm; ++i) {
    const Marker& mk = part.markers[i];
    const bool tape = mk.shape == Marker::Shape::Tape;
    for (int c = 0; c < 3; ++c) {
      mp[4 * i + c] = mk.position[c];
      mn[4 * i + c] = mk.normal[c];
      md[4 * i + c] = mk.direction[c];
      mc[3 * i + c] = mk.color[c];
    }
    mp[4 * i + 3] = tape ? mk.length / 2 : mk.radius;
    mn[4 * i + 3] = tape ? mk.width / 2 : 0;
    md[4 * i + 3] = tape ? 1.0f : 0.0f;
  }
  if (nm > 0) {
    glUniform4fv(S.u_marker_pos, kMaxMarkersPerPart, mp);
    glUniform4fv(S.u_marker_nrm, kMaxMarkersPerPart, mn);
    glUniform4fv(S.u_marker_dir, kMaxMarkersPerPart, md);
    glUniform3fv(S.u_marker_color, kMaxMarkersPerPart, mc);
  }
  glBindVertexArray(g.vao);
  glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
}

RenderResult Renderer::Impl::readBack(const Intrinsics& k, const RenderOutputs& out) {
  RenderResult r;
  const int W = k.width, H = k.height;
  if (out.color) {
    // BGRA matches the RGBA8 attachment's 4-byte layout, which Mesa copies without a per-pixel
    // repack; dropping alpha with OpenCV's vectorised conversion is cheaper than GL_BGR.
    bgra.create(H, W, CV_8UC4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, W, H, GL_BGRA, GL_UNSIGNED_BYTE, bgra.data);
    cv::cvtColor(bgra, r.color, cv::COLOR_BGRA2BGR);
  }
  if (out.depth) {
    r.depth.create(H, W, CV_32FC1);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, W, H, GL_RED, GL_FLOAT, r.depth.data);
  }
  if (out.object_id) {
    r.object_id.create(H, W, CV_32SC1);
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glReadPixels(0, 0, W, H, GL_RED_INTEGER, GL_INT, r.object_id.data);
  }
  if (out.surface) {
    r.surface.create(H, W, CV_32FC4);
    glReadBuffer(GL_COLOR_ATTACHMENT3);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_FLOAT, r.surface.data);
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw UnavailableError("Renderer: OpenGL error " + std::to_string(err));
  return r;
}

RenderResult Renderer::Impl::renderIdeal(const Scene& scene, const Intrinsics& k,
                                         const Eigen::Isometry3d& T_world_in_camera,
                                         const RenderOutputs& out) {
  clearTargets(scene, k, out);
  if (!scene.background.image.empty() && out.color) drawBackgroundImage(scene);
  const GLenum none = GL_NONE;
  const GLenum sel[4] = {out.color ? GLenum(GL_COLOR_ATTACHMENT0) : none,
                         out.depth ? GLenum(GL_COLOR_ATTACHMENT1) : none,
                         out.object_id ? GLenum(GL_COLOR_ATTACHMENT2) : none,
                         out.surface ? GLenum(GL_COLOR_ATTACHMENT3) : none};
  glDrawBuffers(4, sel);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glFrontFace(GL_CW);  // the projection keeps image rows top-down, which mirrors the winding
  Frame f = frameUniforms(scene, k, T_world_in_camera, out);
  glActiveTexture(GL_TEXTURE0);
  ++frame;

  std::vector<Draw> opaque, transparent;
  for (const auto& obj : scene.objects) {
    if (!obj.model) throw InvalidArgument("Scene.objects: an object has no model");
    if (obj.id <= 0)
      throw InvalidArgument("SceneObject.id = " + std::to_string(obj.id) + ": must be > 0");
    for (const auto& part : obj.model->parts) {
      if (!part.mesh || part.mesh->empty()) continue;
      const Eigen::Isometry3d T = T_world_in_camera * obj.T_model_in_world * part.T_part_in_model;
      Draw d{&part, T.matrix().cast<float>(), T.linear().cast<float>(), obj.id, 0};
      if (part.material.opacity < 1.0f) {
        const Eigen::Vector3f c = part.mesh->bounds().center();
        d.z = (T * c.cast<double>()).z();
        transparent.push_back(d);
      } else {
        opaque.push_back(d);
      }
    }
  }
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  for (const auto& d : opaque) drawPart(f, d);
  if (!transparent.empty()) {
    // Far to near; per part back faces first, then front faces (Eq.-free standard alpha blending).
    std::stable_sort(transparent.begin(), transparent.end(),
                     [](const Draw& a, const Draw& b) { return a.z > b.z; });
    glEnablei(GL_BLEND, 0);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_CULL_FACE);
    for (const auto& d : transparent) {
      glCullFace(GL_FRONT);
      drawPart(f, d);
      glCullFace(GL_BACK);
      drawPart(f, d);
    }
    glDisable(GL_CULL_FACE);
    glDisablei(GL_BLEND, 0);
  }
  glBindVertexArray(0);
  return readBack(k, out);
}

RenderResult Renderer::render(const Scene& scene, const PinholeCamera& camera,
                              const RenderOutputs& outputs) {
  camera.intrinsics().validate();
  impl_->makeCurrent();
  impl_->pruneCaches();
  const Eigen::Isometry3d T_world_in_camera = camera.T_camera_in_world().inverse();
  if (camera.distortion().isZero())
    return impl_->renderIdeal(scene, camera.intrinsics(), T_world_in_camera, outputs);
  const DistortionMap& dm = impl_->distortionMap(camera.intrinsics(), camera.distortion());
  RenderResult ideal = impl_->renderIdeal(scene, dm.ideal, T_world_in_camera, outputs);
  RenderResult r;
  const Rgb& bgc = scene.background.color;
  if (outputs.color)
    cv::remap(ideal.color, r.color, dm.map_x, dm.map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(bgc[2] * 255.0, bgc[1] * 255.0, bgc[0] * 255.0));
  auto gather = [&](const cv::Mat& src, cv::Mat& dst) {
    if (src.empty()) return;
    dst = cv::Mat::zeros(camera.height(), camera.width(), src.type());
    const std::size_t es = src.elemSize();
    // Typed copies for the 4- and 16-byte pixels (depth, ids, surface): a fixed-size copy per
    // pixel instead of a memcpy call.
    auto copy = [&](auto tag) {
      using T = decltype(tag);
      const T* in = reinterpret_cast<const T*>(src.data);
      T* o = reinterpret_cast<T*>(dst.data);
      for (std::size_t i = 0; i < dm.nearest.size(); ++i)
        if (dm.nearest[i] >= 0) o[i] = in[dm.nearest[i]];
    };
    if (es == sizeof(std::uint32_t))
      copy(std::uint32_t{});
    else if (es == sizeof(cv::Vec4f))
      copy(cv::Vec4f{});
    else
      for (std::size_t i = 0; i < dm.nearest.size(); ++i)
        if (dm.nearest[i] >= 0)
          std::memcpy(dst.data + i * es, src.data + static_cast<std::size_t>(dm.nearest[i]) * es,
                      es);
  };
  gather(ideal.depth, r.depth);
  gather(ideal.object_id, r.object_id);
  gather(ideal.surface, r.surface);
  return r;
}

}  // namespace mop::sim
