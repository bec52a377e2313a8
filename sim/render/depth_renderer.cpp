#include "sim/render/depth_renderer.h"

// GL declarations only: every GL entry point is fetched from OSMesa at run time (no GLEW, no
// libGL), so that a process that also loads libGL cannot route our calls to another dispatcher.
#define GL_GLEXT_LEGACY 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>

#include "cell/error.h"

namespace cb::sim {

namespace {

// The GL entry points used here, fetched through OSMesaGetProcAddress.
#define CB_GL_FUNCTIONS(X)                                       \
  X(PFNGLGETERRORPROC_CB, glGetError)                            \
  X(PFNGLGETSTRINGPROC_CB, glGetString)                          \
  X(PFNGLGETINTEGERVPROC_CB, glGetIntegerv)                      \
  X(PFNGLVIEWPORTPROC_CB, glViewport)                            \
  X(PFNGLENABLEPROC_CB, glEnable)                                \
  X(PFNGLDISABLEPROC_CB, glDisable)                              \
  X(PFNGLDEPTHFUNCPROC_CB, glDepthFunc)                          \
  X(PFNGLREADPIXELSPROC_CB, glReadPixels)                        \
  X(PFNGLPIXELSTOREIPROC_CB, glPixelStorei)                      \
  X(PFNGLREADBUFFERPROC_CB, glReadBuffer)                        \
  X(PFNGLDRAWELEMENTSPROC_CB, glDrawElements)                    \
  X(PFNGLCREATESHADERPROC, glCreateShader)                       \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                       \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                     \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                         \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)               \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                       \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                     \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                       \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                         \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)             \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)           \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)               \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                             \
  X(PFNGLUNIFORM3FPROC, glUniform3f)                             \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                           \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                           \
  X(PFNGLBUFFERDATAPROC, glBufferData)                           \
  X(PFNGLBUFFERSUBDATAPROC, glBufferSubData)                     \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                 \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                 \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)         \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray) \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                 \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                 \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)   \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)               \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)               \
  X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)         \
  X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                         \
  X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv)

// Core 1.0/1.1 prototypes have no PFN typedefs in gl.h; declare them here.
typedef GLenum(APIENTRYP PFNGLGETERRORPROC_CB)(void);
typedef const GLubyte*(APIENTRYP PFNGLGETSTRINGPROC_CB)(GLenum);
typedef void(APIENTRYP PFNGLGETINTEGERVPROC_CB)(GLenum, GLint*);
typedef void(APIENTRYP PFNGLVIEWPORTPROC_CB)(GLint, GLint, GLsizei, GLsizei);
typedef void(APIENTRYP PFNGLENABLEPROC_CB)(GLenum);
typedef void(APIENTRYP PFNGLDISABLEPROC_CB)(GLenum);
typedef void(APIENTRYP PFNGLDEPTHFUNCPROC_CB)(GLenum);
typedef void(APIENTRYP PFNGLREADPIXELSPROC_CB)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum,
                                               void*);
typedef void(APIENTRYP PFNGLPIXELSTOREIPROC_CB)(GLenum, GLint);
typedef void(APIENTRYP PFNGLREADBUFFERPROC_CB)(GLenum);
typedef void(APIENTRYP PFNGLDRAWELEMENTSPROC_CB)(GLenum, GLsizei, GLenum, const void*);

struct GlFunctions {
#define CB_GL_MEMBER(type, name) type name = nullptr;
  CB_GL_FUNCTIONS(CB_GL_MEMBER)
#undef CB_GL_MEMBER

  /// Fetches every entry point; throws cb::Error naming the first one missing.
  void Load() {
#define CB_GL_LOAD(type, name)                                \
  name = reinterpret_cast<type>(OSMesaGetProcAddress(#name)); \
  if (name == nullptr)                                        \
    throw Error(std::string("DepthRenderer: OSMesa does not provide GL function ") + #name);
    CB_GL_FUNCTIONS(CB_GL_LOAD)
#undef CB_GL_LOAD
  }
};

// OSMesa keeps one drawable per (format, size) shared by all contexts and stores the user buffer
// pointer in it at every MakeCurrent. We never draw into that drawable (all rendering goes to an
// FBO), so every renderer binds the same 1x1 dummy buffer, and binding is serialised: two
// contexts then never race on the drawable's lazily created textures nor on the pointer.
std::mutex& MakeCurrentMutex() {
  static std::mutex m;
  return m;
}
uint8_t g_dummy_pixel[4] = {0, 0, 0, 0};

constexpr const char* kVertexShaderBody = R"(
layout(location = 0) in vec3 a_position;  // world frame [m]
layout(location = 1) in vec3 a_normal;    // world frame, any length (0 = unknown)
uniform mat4 u_camera_T_world;
uniform mat4 u_clip_T_camera;
out vec3 v_position;  // camera frame (OpenCV: x right, y down, z forward) [m]
out vec3 v_normal;    // camera frame
#ifdef CB_TEXTURE
out vec3 v_world;     // world frame [m], for the solid texture
#endif
void main() {
  vec4 p = u_camera_T_world * vec4(a_position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_camera_T_world) * a_normal;
#ifdef CB_TEXTURE
  v_world = a_position;
#endif
  gl_Position = u_clip_T_camera * p;
}
)";

// The procedural texture (SurfaceTexture): value noise on an integer lattice hashed with a
// 32-bit integer mixer (the "lowbias32" constants of Wellons' hash-prospector), trilinear with
// a smoothstep fade, three octaves; woven warp / weft modulation on cloth. Constants arrive as
// #defines (CB_SEED, CB_SCALE, CB_WEAVE, CB_CONTRAST), so the program is fixed per renderer.
constexpr const char* kTextureFunctions = R"(
#ifdef CB_TEXTURE
in vec3 v_world;
uint cb_mix(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return x;
}
float cb_lattice(ivec3 c, uint salt) {
  uint h = cb_mix(uint(c.x) ^ cb_mix(uint(c.y) ^ cb_mix(uint(c.z) ^ cb_mix(CB_SEED ^ salt))));
  return float(h >> 8) * (1.0 / 16777215.0);
}
float cb_noise(vec3 p, uint salt) {
  vec3 f = floor(p);
  vec3 t = p - f;
  t = t * t * (3.0 - 2.0 * t);
  ivec3 c = ivec3(f);
  float a = mix(cb_lattice(c, salt), cb_lattice(c + ivec3(1, 0, 0), salt), t.x);
  float b = mix(cb_lattice(c + ivec3(0, 1, 0), salt), cb_lattice(c + ivec3(1, 1, 0), salt), t.x);
  float d = mix(cb_lattice(c + ivec3(0, 0, 1), salt), cb_lattice(c + ivec3(1, 0, 1), salt), t.x);
  float e = mix(cb_lattice(c + ivec3(0, 1, 1), salt), cb_lattice(c + ivec3(1, 1, 1), salt), t.x);
  return mix(mix(a, b, t.y), mix(d, e, t.y), t.z);
}
// albedo factor in [1 - CB_CONTRAST, 1]
float cb_albedo(vec3 w, bool cloth) {
  float n;
  vec3 p = w / CB_SCALE;
  if (cloth) {
    n = 0.3 * cb_noise(p * 0.25, 1u) + 0.35 * cb_noise(p * 0.5, 2u) + 0.35 * cb_noise(p, 3u);
    // warp and weft: two raised-cosine stripe sets, crossing, over the noise
    float k = 6.283185307 / CB_WEAVE;
    float weave = 0.5 + 0.25 * (cos(k * w.x) + cos(k * w.y));
    n = 0.75 * n + 0.25 * weave;
  } else {
    // the table: isotropic noise (a grain along the baseline would leave the matcher
    // ambiguous), its own lattice, a coarser finest octave
    n = 0.3 * cb_noise(p * 0.2, 11u) + 0.35 * cb_noise(p * 0.4, 12u) +
        0.35 * cb_noise(p * 0.8, 13u);
  }
  // stretch the noise's concentrated middle towards [0, 1] before the contrast
  n = clamp((n - 0.5) * 2.2 + 0.5, 0.0, 1.0);
  return 1.0 - CB_CONTRAST * (1.0 - n);
}
#endif
)";

// Output 0 (R32F): camera z [m], negated on kCloth meshes, so that one float target carries both
// depth and mask (z > near > 0 on every visible fragment; 0 = cleared = no surface). Output 1
// (RGBA8, only in the RGB variant): the shaded colour in B, G, R order, so that reading GL_RGB
// gives OpenCV's BGR without a swizzle. The depth-only variant has no colour maths at all.
constexpr const char* kFragmentShaderBody = R"(
in vec3 v_position;
in vec3 v_normal;
uniform vec3 u_bgr;       // mesh colour, BGR in [0, 1]
uniform float u_is_cloth; // 1 for kCloth meshes, else 0
layout(location = 0) out float o_z;
#ifdef CB_RGB
layout(location = 1) out vec4 o_bgr;
#endif
void main() {
  o_z = u_is_cloth > 0.5 ? -v_position.z : v_position.z;
#ifdef CB_RGB
  // Lambert with a headlight at the camera centre, two-sided (cloth has two faces), plus a
  // constant ambient term so that grazing surfaces stay visible.
  float lambert = 1.0;
  float nn = dot(v_normal, v_normal);
  float pp = dot(v_position, v_position);
  if (nn > 1e-30 && pp > 1e-30)
    lambert = abs(dot(v_normal, v_position)) * inversesqrt(nn * pp);
#ifdef CB_TEXTURE
  o_bgr = vec4(u_bgr * cb_albedo(v_world, u_is_cloth > 0.5) * (0.25 + 0.75 * lambert), 1.0);
#else
  o_bgr = vec4(u_bgr * (0.25 + 0.75 * lambert), 1.0);
#endif
#endif
}
)";

// Copies `fresh` into the GL buffer `buffer` (bound to `target`) when it differs from `last`:
// the whole buffer when the size changed, else only the span from the first to the last changed
// element. Returns the bytes uploaded and leaves `last` equal to `fresh`.
template <typename T>
int64_t UploadChanged(const GlFunctions& gl, GLenum target, GLuint buffer, std::vector<T>* fresh,
                      std::vector<T>* last) {
  gl.glBindBuffer(target, buffer);
  int64_t bytes = 0;
  if (fresh->size() != last->size()) {
    bytes = static_cast<int64_t>(fresh->size() * sizeof(T));
    gl.glBufferData(target, bytes, fresh->empty() ? nullptr : fresh->data(), GL_DYNAMIC_DRAW);
  } else {
    const size_t n = fresh->size();
    size_t first = 0;
    while (first < n && (*fresh)[first] == (*last)[first]) ++first;
    if (first < n) {
      size_t end = n;
      while (end > first && (*fresh)[end - 1] == (*last)[end - 1]) --end;
      bytes = static_cast<int64_t>((end - first) * sizeof(T));
      gl.glBufferSubData(target, static_cast<GLintptr>(first * sizeof(T)), bytes,
                         fresh->data() + first);
    }
  }
  std::swap(*fresh, *last);
  return bytes;
}

std::string GlErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default:
      return "GL error " + std::to_string(e);
  }
}

}  // namespace

bool SurfaceTexture::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(scale) && scale > 0))
    return fail("texture scale must be positive and finite");
  if (!(std::isfinite(weave_period) && weave_period > 0))
    return fail("texture weave_period must be positive and finite");
  if (!(contrast >= 0 && contrast <= 1)) return fail("texture contrast must be in [0, 1]");
  return true;
}

bool DepthRendererOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(near_clip) && near_clip > 0))
    return fail("near_clip must be positive and finite");
  if (!(std::isfinite(far_clip) && far_clip > near_clip))
    return fail("far_clip must be finite and greater than near_clip");
  if (depth_source != DepthSource::kEyeZFloat && depth_source != DepthSource::kDepthBuffer32F &&
      depth_source != DepthSource::kDepthBuffer24)
    return fail("depth_source is not a known DepthSource");
  if (texture.enabled && !texture.IsValid(why)) return false;
  return true;
}

struct DepthRenderer::Impl {
  // Buffers of one mesh slot, with copies of what they hold so that unchanged data is not sent.
  struct Slot {
    GLuint vao = 0, positions = 0, normals = 0, indices = 0;
    std::vector<float> last_positions, last_normals;
    std::vector<uint32_t> last_indices;
  };

  CameraModel camera;
  bool pose_changed = false;  // SetCameraPose since the last render: uniforms to refresh
  DepthRendererOptions options;
  RenderStats stats;
  std::mutex mutex;  // one Render at a time per renderer
  OSMesaContext context = nullptr;
  GlFunctions gl;
  GLuint program = 0, fbo = 0;
  GLuint rb_z = 0, rb_bgr = 0, rb_depth = 0;
  GLint loc_bgr = -1, loc_is_cloth = -1;
  std::vector<Slot> slots;
  // Per-frame scratch, kept to avoid allocations.
  std::vector<float> positions, normals;
  std::vector<uint32_t> indices;
  std::vector<uint8_t> finite;
  std::vector<float> scratch_z;  // signed eye z when the depth comes from the depth buffer
  // Output images of the previous frame, reused when the caller has let go of them: a fresh
  // 1-10 MB allocation per frame is returned to the OS by free() and page-faulted back in by the
  // next read-back; perf put that at 9 of 10 ms main-thread CPU per 640 x 480 frame.
  cv::Mat pool_depth, pool_mask, pool_rgb;

  static cv::Mat Acquire(cv::Mat* pool, int rows, int cols, int type) {
    if (pool->empty() || pool->u == nullptr || pool->u->refcount != 1)
      *pool = cv::Mat(rows, cols, type);
    return *pool;  // shares the data; refcount 2 until the caller drops the frame
  }

  ~Impl() {
    if (context != nullptr) {
      // Destroying an unshared context frees its programs, buffers and framebuffers.
      std::lock_guard<std::mutex> lock(MakeCurrentMutex());
      OSMesaDestroyContext(context);
    }
  }

  void MakeCurrent() {
    std::lock_guard<std::mutex> lock(MakeCurrentMutex());
    if (!OSMesaMakeCurrent(context, g_dummy_pixel, GL_UNSIGNED_BYTE, 1, 1))
      throw Error("DepthRenderer: OSMesaMakeCurrent failed");
  }
  void Release() {
    std::lock_guard<std::mutex> lock(MakeCurrentMutex());
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  }

  void CheckGl(const char* where) {
    const GLenum e = gl.glGetError();
    if (e != GL_NO_ERROR)
      throw Error(std::string("DepthRenderer: ") + GlErrorName(e) + " " + where);
  }

  GLuint Compile(GLenum type, const char* source) {
    const GLuint s = gl.glCreateShader(type);
    gl.glShaderSource(s, 1, &source, nullptr);
    gl.glCompileShader(s);
    GLint ok = 0;
    gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.glGetShaderInfoLog(s, sizeof(log) - 1, nullptr, log);
      throw Error(std::string("DepthRenderer: shader does not compile: ") + log);
    }
    return s;
  }

  void Init() {
    // 0 depth bits: the window buffer is a 1x1 dummy; depth lives in the FBO.
    context = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (context == nullptr) throw Error("DepthRenderer: OSMesaCreateContextExt failed");
    MakeCurrent();
    try {
      InitGl();
    } catch (...) {
      Release();
      throw;
    }
    Release();
  }

  void InitGl() {
    gl.Load();
    const char* version = reinterpret_cast<const char*>(gl.glGetString(GL_VERSION));
    int major = 0, minor = 0;
    if (version == nullptr || std::sscanf(version, "%d.%d", &major, &minor) != 2 ||
        major * 10 + minor < 33)
      throw Error(std::string("DepthRenderer: needs OpenGL 3.3, OSMesa gives ") +
                  (version ? version : "none"));
    GLint max_rb = 0, max_vp[2] = {0, 0};
    gl.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    gl.glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_vp);
    const int limit_w = std::min(max_rb, max_vp[0]), limit_h = std::min(max_rb, max_vp[1]);
    if (camera.width > limit_w || camera.height > limit_h)
      throw Error("DepthRenderer: image " + std::to_string(camera.width) + "x" +
                  std::to_string(camera.height) + " exceeds the GL limit " +
                  std::to_string(limit_w) + "x" + std::to_string(limit_h));

    const bool texture = options.render_rgb && options.texture.enabled;
    std::string defines;
    if (texture) {
      char buf[256];
      std::snprintf(buf, sizeof(buf),
                    "#define CB_TEXTURE 1\n#define CB_SEED %uu\n#define CB_SCALE %.9g\n"
                    "#define CB_WEAVE %.9g\n#define CB_CONTRAST %.9g\n",
                    static_cast<unsigned>(options.texture.seed), options.texture.scale,
                    options.texture.weave_period, options.texture.contrast);
      defines = buf;
    }
    const std::string vs_source = std::string("#version 330 core\n") + defines + kVertexShaderBody;
    const GLuint vs = Compile(GL_VERTEX_SHADER, vs_source.c_str());
    const std::string fs_source = std::string("#version 330 core\n") +
                                  (options.render_rgb ? "#define CB_RGB 1\n" : "") + defines +
                                  (texture ? kTextureFunctions : "") + kFragmentShaderBody;
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, fs_source.c_str());
    program = gl.glCreateProgram();
    gl.glAttachShader(program, vs);
    gl.glAttachShader(program, fs);
    gl.glLinkProgram(program);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    GLint ok = 0;
    gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
      throw Error(std::string("DepthRenderer: shader program does not link: ") + log);
    }
    gl.glUseProgram(program);
    loc_bgr = gl.glGetUniformLocation(program, "u_bgr");
    loc_is_cloth = gl.glGetUniformLocation(program, "u_is_cloth");
    SetCameraUniforms();

    const int w = camera.width, h = camera.height;
    gl.glGenFramebuffers(1, &fbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto attach = [&](GLuint* rb, GLenum format, GLenum attachment) {
      gl.glGenRenderbuffers(1, rb);
      gl.glBindRenderbuffer(GL_RENDERBUFFER, *rb);
      gl.glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *rb);
    };
    attach(&rb_z, GL_R32F, GL_COLOR_ATTACHMENT0);
    if (options.render_rgb) attach(&rb_bgr, GL_RGBA8, GL_COLOR_ATTACHMENT1);
    attach(&rb_depth,
           options.depth_source == DepthSource::kDepthBuffer24 ? GL_DEPTH_COMPONENT24
                                                               : GL_DEPTH_COMPONENT32F,
           GL_DEPTH_ATTACHMENT);
    CheckGl("while allocating the framebuffer (image too large for memory?)");
    const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw Error("DepthRenderer: framebuffer incomplete (status " + std::to_string(status) + ")");
    const GLenum draw[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.glDrawBuffers(options.render_rgb ? 2 : 1, draw);
    gl.glViewport(0, 0, w, h);
    gl.glEnable(GL_DEPTH_TEST);
    gl.glDepthFunc(GL_LESS);
    gl.glDisable(GL_CULL_FACE);  // cloth is seen from both sides; the projection flips y anyway
    gl.glDisable(GL_DITHER);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    CheckGl("during set-up");
  }

  // Camera frame -> clip space reproducing CameraModel::Project exactly. GL pixel (i, j) covers
  // window [i, i + 1] x [j, j + 1], centre i + 0.5; CameraModel pixel u has its centre at u. So
  // x_window = u + 0.5 = fx x / z + cx + 0.5 and x_ndc = 2 x_window / W - 1, and the same for y
  // with image row v mapped to GL row v (row 0 of glReadPixels = image row 0: no flip needed).
  // Depth: z_ndc = -1 at z = near, +1 at z = far; clip w = camera z.
  void SetCameraUniforms() {
    const double w = camera.width, h = camera.height;
    const double n = options.near_clip, f = options.far_clip;
    Eigen::Matrix4d clip_T_camera = Eigen::Matrix4d::Zero();
    clip_T_camera(0, 0) = 2.0 * camera.fx / w;
    clip_T_camera(0, 2) = (2.0 * camera.cx + 1.0) / w - 1.0;
    clip_T_camera(1, 1) = 2.0 * camera.fy / h;
    clip_T_camera(1, 2) = (2.0 * camera.cy + 1.0) / h - 1.0;
    clip_T_camera(2, 2) = (f + n) / (f - n);
    clip_T_camera(2, 3) = -2.0 * n * f / (f - n);
    clip_T_camera(3, 2) = 1.0;
    const Eigen::Matrix4d camera_T_world = camera.world_T_camera.inverse().matrix();
    const Eigen::Matrix4f a = camera_T_world.cast<float>(), b = clip_T_camera.cast<float>();
    // Eigen matrices are column-major, as GL expects with transpose = GL_FALSE.
    gl.glUniformMatrix4fv(gl.glGetUniformLocation(program, "u_camera_T_world"), 1, GL_FALSE,
                          a.data());
    gl.glUniformMatrix4fv(gl.glGetUniformLocation(program, "u_clip_T_camera"), 1, GL_FALSE,
                          b.data());
  }

  // Validates the mesh, refreshes slot buffers (only what changed) and draws it.
  void DrawMesh(size_t index, const TriangleMesh& mesh) {
    if (slots.size() <= index) slots.resize(index + 1);
    Slot& slot = slots[index];
    if (slot.vao == 0) {
      gl.glGenVertexArrays(1, &slot.vao);
      gl.glBindVertexArray(slot.vao);
      GLuint b[3];
      gl.glGenBuffers(3, b);
      slot.positions = b[0];
      slot.normals = b[1];
      slot.indices = b[2];
      gl.glBindBuffer(GL_ARRAY_BUFFER, slot.positions);
      gl.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      gl.glEnableVertexAttribArray(0);
      if (options.render_rgb) {
        gl.glBindBuffer(GL_ARRAY_BUFFER, slot.normals);
        gl.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        gl.glEnableVertexAttribArray(1);
      }
      gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, slot.indices);  // recorded in the VAO
    }
    gl.glBindVertexArray(slot.vao);

    const size_t nv = mesh.vertices.size();
    finite.assign(nv, 0);
    positions.resize(3 * nv);
    for (size_t i = 0; i < nv; ++i) {
      const Eigen::Vector3f& p = mesh.vertices[i];
      finite[i] = p.allFinite() ? 1 : 0;
      // Non-finite positions never reach GL (their triangles are dropped below).
      for (int k = 0; k < 3; ++k) positions[3 * i + k] = finite[i] ? p[k] : 0.0f;
    }
    indices.clear();
    indices.reserve(3 * mesh.triangles.size());
    if (options.render_rgb) normals.assign(3 * nv, 0.0f);
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      if (tri[0] >= nv || tri[1] >= nv || tri[2] >= nv)
        throw Error("DepthRenderer: mesh " + std::to_string(index) + " triangle " +
                    std::to_string(t) + " refers to vertex " +
                    std::to_string(std::max({tri[0], tri[1], tri[2]})) + " but the mesh has " +
                    std::to_string(nv) + " vertices");
      if (!(finite[tri[0]] && finite[tri[1]] && finite[tri[2]])) {
        ++stats.triangles_skipped;
        continue;
      }
      indices.insert(indices.end(), tri.begin(), tri.end());
      if (options.render_rgb) {
        // Area-weighted vertex normals: the cross product's length is twice the area.
        const Eigen::Vector3f& a = mesh.vertices[tri[0]];
        const Eigen::Vector3f n = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
        for (uint32_t v : tri)
          for (int k = 0; k < 3; ++k) normals[3 * v + k] += n[k];
      }
    }
    stats.triangles_drawn += static_cast<int64_t>(indices.size() / 3);
    stats.bytes_uploaded +=
        UploadChanged(gl, GL_ARRAY_BUFFER, slot.positions, &positions, &slot.last_positions);
    if (options.render_rgb)
      stats.bytes_uploaded +=
          UploadChanged(gl, GL_ARRAY_BUFFER, slot.normals, &normals, &slot.last_normals);
    stats.bytes_uploaded +=
        UploadChanged(gl, GL_ELEMENT_ARRAY_BUFFER, slot.indices, &indices, &slot.last_indices);
    if (slot.last_indices.empty()) return;

    gl.glUniform1f(loc_is_cloth, mesh.label == MeshLabel::kCloth ? 1.0f : 0.0f);
    gl.glUniform3f(loc_bgr, mesh.color[2] / 255.0f, mesh.color[1] / 255.0f, mesh.color[0] / 255.0f);
    gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(slot.last_indices.size()), GL_UNSIGNED_INT,
                      nullptr);
  }

  Frame RenderLocked(const std::vector<const TriangleMesh*>& meshes, double timestamp) {
    stats = RenderStats{};
    const int w = camera.width, h = camera.height;
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.glUseProgram(program);
    if (pose_changed) {
      SetCameraUniforms();
      pose_changed = false;
    }
    const GLfloat zero[4] = {0, 0, 0, 0}, black[4] = {0, 0, 0, 1}, far_depth[1] = {1};
    gl.glClearBufferfv(GL_COLOR, 0, zero);  // z = 0 marks "no surface" (NaN after readback)
    if (options.render_rgb) gl.glClearBufferfv(GL_COLOR, 1, black);
    gl.glClearBufferfv(GL_DEPTH, 0, far_depth);
    // Near-to-far by kind (cloth and robots lie on the table), so that the early depth test
    // rejects the table's hidden fragments before shading; ties at exactly equal depth go to
    // the earlier drawn mesh (GL_LESS).
    for (MeshLabel label :
         {MeshLabel::kCloth, MeshLabel::kRobot, MeshLabel::kOther, MeshLabel::kTable}) {
      for (size_t i = 0; i < meshes.size(); ++i)
        if (meshes[i] != nullptr && meshes[i]->label == label) DrawMesh(i, *meshes[i]);
    }
    for (size_t i = 0; i < meshes.size(); ++i) {  // labels outside the enum, last
      const TriangleMesh* m = meshes[i];
      if (m != nullptr && m->label != MeshLabel::kCloth && m->label != MeshLabel::kRobot &&
          m->label != MeshLabel::kOther && m->label != MeshLabel::kTable)
        DrawMesh(i, *m);
    }
    gl.glBindVertexArray(0);

    Frame frame;
    frame.camera = camera;
    frame.timestamp = timestamp;
    frame.depth = Acquire(&pool_depth, h, w, CV_32F);
    frame.mask = Acquire(&pool_mask, h, w, CV_8U);
    const size_t count = frame.depth.total();
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    // Signed eye z: negative on cloth, 0 where nothing was drawn.
    float* signed_z = frame.depth.ptr<float>();
    if (options.depth_source != DepthSource::kEyeZFloat) {
      scratch_z.resize(count);
      signed_z = scratch_z.data();
    }
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, signed_z);
    uint8_t* mask = frame.mask.ptr<uint8_t>();
    float* z = frame.depth.ptr<float>();
    if (options.depth_source == DepthSource::kEyeZFloat) {
      for (size_t i = 0; i < count; ++i) {
        const float s = signed_z[i];
        mask[i] = s < 0.0f ? 255 : 0;
        z[i] = s != 0.0f ? std::abs(s) : kNaN;
      }
    } else {
      for (size_t i = 0; i < count; ++i) mask[i] = signed_z[i] < 0.0f ? 255 : 0;
      gl.glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, z);
      const double n = options.near_clip, f = options.far_clip;
      for (size_t i = 0; i < count; ++i) {
        const double d = z[i];
        z[i] =
            d >= 1.0 ? kNaN : static_cast<float>(2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n)));
      }
    }
    if (options.render_rgb) {
      frame.rgb = Acquire(&pool_rgb, h, w, CV_8UC3);
      gl.glReadBuffer(GL_COLOR_ATTACHMENT1);
      gl.glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, frame.rgb.data);
    }
    CheckGl("while rendering");
    return frame;
  }
};

DepthRenderer::DepthRenderer(const CameraModel& camera, const DepthRendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!camera.IsValid(&why)) throw Error("DepthRenderer: invalid camera: " + why);
  for (double k : camera.dist)
    if (k != 0.0)
      throw Error(
          "DepthRenderer: the camera has lens distortion, but the renderer produces an "
          "undistorted pinhole image; pass a camera with dist = 0");
  if (!options.IsValid(&why)) throw Error("DepthRenderer: invalid options: " + why);
  impl_->camera = camera;
  impl_->options = options;
  impl_->Init();
}

DepthRenderer::~DepthRenderer() = default;

Frame DepthRenderer::Render(const std::vector<const TriangleMesh*>& meshes, double timestamp) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->MakeCurrent();
  try {
    Frame f = impl_->RenderLocked(meshes, timestamp);
    impl_->Release();
    return f;
  } catch (...) {
    impl_->Release();
    throw;
  }
}

void DepthRenderer::SetCameraPose(const Eigen::Isometry3d& world_T_camera) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  CameraModel moved = impl_->camera;
  moved.world_T_camera = world_T_camera;
  std::string why;
  if (!moved.IsValid(&why)) throw Error("DepthRenderer: invalid camera pose: " + why);
  impl_->camera = moved;
  impl_->pose_changed = true;
}

const CameraModel& DepthRenderer::camera() const { return impl_->camera; }
const DepthRendererOptions& DepthRenderer::options() const { return impl_->options; }
const RenderStats& DepthRenderer::last_stats() const { return impl_->stats; }

}  // namespace cb::sim
