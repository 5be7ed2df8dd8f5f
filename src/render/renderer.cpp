// Offscreen renderer: EGL (surfaceless) + OpenGL 3.3 core (see renderer.h).
//
// GL entry points come from libglvnd's libOpenGL, which exports the whole
// core API and dispatches to the context's vendor library (Mesa here), so no
// loader is needed. Shading (docs/rendering.md, "Renderer"): a studio rig
// that moves with the camera (warm key light from the upper left, cool fill
// from the right, a rim light from behind, a sky/ground ambient), wrapped
// diffuse lighting whose wrap is wider in red than in blue (a cheap stand-in
// for light scattered under the skin), a faint Fresnel-weighted highlight on
// skin and a sharper one on nails, and a filmic tone curve.

#include "handshape/render/renderer.h"

#define EGL_EGLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#include "handshape/core/assert.h"
#include "handshape/mesh/hand_look.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace handshape {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in float px;
layout(location = 1) in float py;
layout(location = 2) in float pz;
layout(location = 3) in float nx;
layout(location = 4) in float ny;
layout(location = 5) in float nz;
layout(location = 6) in float nail;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_position;
out vec3 v_normal;
out float v_nail;
void main() {
  vec4 p = u_view * vec4(px, py, pz, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_view) * vec3(nx, ny, nz);
  v_nail = nail;
  gl_Position = u_projection * p;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in float v_nail;
uniform vec3 u_skin;   // linear albedo
uniform vec3 u_nail;
// The look (mesh/hand_look.h): nail edges, highlights, the camera's rig.
uniform vec2 u_nail_edges;
uniform vec2 u_shininess;  // skin, nail
uniform vec2 u_specular;   // skin, nail
uniform vec3 u_light_dir[3];
uniform vec3 u_light_color[3];
uniform vec3 u_sky;
uniform vec3 u_ground;
uniform float u_ambient;
out vec4 o_color;

vec3 wrapDiffuse(vec3 n, vec3 l, vec3 wrap) {
  float d = dot(n, l);
  return max((vec3(d) + wrap) / (1.0 + wrap), 0.0);
}

vec3 tonemap(vec3 x) {  // Narkowicz's fit of the ACES filmic curve
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-v_position);
  float nail = smoothstep(u_nail_edges.x, u_nail_edges.y, v_nail);
  vec3 albedo = mix(u_skin, u_nail, nail);
  // Wrapped diffuse, wider in red than in blue: light scattered under the
  // skin, which the nail plate hardly has.
  vec3 wrap = mix(vec3(0.50, 0.28, 0.20), vec3(0.15), nail);
  float shininess = mix(u_shininess.x, u_shininess.y, nail);
  float spec_strength = mix(u_specular.x, u_specular.y, nail);

  vec3 color = vec3(0.0);
  float fresnel = 0.028 + 0.972 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
  for (int i = 0; i < 3; ++i) {
    vec3 l = normalize(u_light_dir[i]);
    vec3 h = normalize(l + v);
    color += u_light_color[i] * albedo * wrapDiffuse(n, l, wrap);
    float s = pow(max(dot(n, h), 0.0), shininess) * step(0.0, dot(n, l));
    color += u_light_color[i] * s * spec_strength * (0.25 + 0.75 * fresnel);
  }
  color += albedo * mix(u_ground, u_sky, 0.5 + 0.5 * n.y) * u_ambient;
  o_color = vec4(pow(tonemap(color), vec3(1.0 / 2.2)), 1.0);
}
)";

constexpr const char* kBackgroundVertex = R"(#version 330 core
out float v_t;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  v_t = 0.5 * (p.y + 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

constexpr const char* kBackgroundFragment = R"(#version 330 core
in float v_t;
uniform vec3 u_top;
uniform vec3 u_bottom;
out vec4 o_color;
void main() { o_color = vec4(mix(u_bottom, u_top, clamp(v_t, 0.0, 1.0)), 1.0); }
)";

std::string eglErrorText(const char* what) {
  return std::string(what) + " failed (EGL error 0x" + [] {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04x", static_cast<unsigned>(eglGetError()));
    return std::string(buf);
  }() + ")";
}

Result<GLuint> compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    return Error{std::string("shader compilation failed: ") + log};
  }
  return s;
}

Result<GLuint> link(const char* vs, const char* fs) {
  Result<GLuint> v = compile(GL_VERTEX_SHADER, vs);
  if (!v) return v;
  Result<GLuint> f = compile(GL_FRAGMENT_SHADER, fs);
  if (!f) return f;
  const GLuint p = glCreateProgram();
  glAttachShader(p, v.value());
  glAttachShader(p, f.value());
  glLinkProgram(p);
  glDeleteShader(v.value());
  glDeleteShader(f.value());
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    return Error{std::string("shader link failed: ") + log};
  }
  return p;
}

}  // namespace

struct Renderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint program = 0, background = 0;
  GLuint vao = 0, empty_vao = 0;
  std::array<GLuint, 7> streams{};  // px py pz nx ny nz nail
  GLuint index_buffer = 0;
  GLsizei index_count = 0;
  std::size_t vertex_count = 0;
  // Framebuffers, recreated when the size or sample count changes.
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;
  int fb_width = 0, fb_height = 0, fb_samples = 0;

  ~Impl() {
    if (display == EGL_NO_DISPLAY) return;
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
      releaseFramebuffers();
      glDeleteBuffers(static_cast<GLsizei>(streams.size()), streams.data());
      glDeleteBuffers(1, &index_buffer);
      glDeleteVertexArrays(1, &vao);
      glDeleteVertexArrays(1, &empty_vao);
      glDeleteProgram(program);
      glDeleteProgram(background);
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    // The display is left initialised: it is a process-wide singleton (the
    // same handle for every Renderer), and eglTerminate unloads Mesa's
    // driver, whose few internal allocations then look like leaks of an
    // unknown module to LeakSanitizer. Our context is destroyed above.
    eglReleaseThread();
  }

  void releaseFramebuffers() {
    glDeleteFramebuffers(1, &msaa_fbo);
    glDeleteFramebuffers(1, &resolve_fbo);
    glDeleteRenderbuffers(1, &msaa_color);
    glDeleteRenderbuffers(1, &msaa_depth);
    glDeleteRenderbuffers(1, &resolve_color);
    msaa_fbo = resolve_fbo = msaa_color = msaa_depth = resolve_color = 0;
    fb_width = fb_height = fb_samples = 0;
  }

  Status ensureFramebuffers(int w, int h, int samples) {
    if (w == fb_width && h == fb_height && samples == fb_samples) return Ok{};
    releaseFramebuffers();
    glGenFramebuffers(1, &msaa_fbo);
    glGenRenderbuffers(1, &msaa_color);
    glGenRenderbuffers(1, &msaa_depth);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"multisampled framebuffer incomplete"};
    glGenFramebuffers(1, &resolve_fbo);
    glGenRenderbuffers(1, &resolve_color);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"resolve framebuffer incomplete"};
    fb_width = w;
    fb_height = h;
    fb_samples = samples;
    return Ok{};
  }
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create() {
  auto impl = std::make_unique<Impl>();
  impl->display =
      eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl->display == EGL_NO_DISPLAY)
    return Error{eglErrorText("eglGetPlatformDisplay(surfaceless)") +
                 ": is Mesa's libegl-mesa0 installed?"};
  EGLint major = 0, minor = 0;
  if (!eglInitialize(impl->display, &major, &minor)) {
    impl->display = EGL_NO_DISPLAY;
    return Error{eglErrorText("eglInitialize")};
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return Error{eglErrorText("eglBindAPI(OpenGL)")};
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(impl->display, config_attributes, &config, 1, &count) || count == 0)
    return Error{eglErrorText("eglChooseConfig(OpenGL)")};
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       3,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  impl->context = eglCreateContext(impl->display, config, EGL_NO_CONTEXT, context_attributes);
  if (impl->context == EGL_NO_CONTEXT) return Error{eglErrorText("eglCreateContext(3.3 core)")};
  if (!eglMakeCurrent(impl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl->context))
    return Error{eglErrorText("eglMakeCurrent(surfaceless)")};

  Result<GLuint> program = link(kVertexShader, kFragmentShader);
  if (!program) return Error{program.error()};
  impl->program = program.value();
  Result<GLuint> background = link(kBackgroundVertex, kBackgroundFragment);
  if (!background) return Error{background.error()};
  impl->background = background.value();

  glGenVertexArrays(1, &impl->vao);
  glGenVertexArrays(1, &impl->empty_vao);
  glGenBuffers(static_cast<GLsizei>(impl->streams.size()), impl->streams.data());
  glGenBuffers(1, &impl->index_buffer);
  glBindVertexArray(impl->vao);
  for (GLuint a = 0; a < impl->streams.size(); ++a) {
    glBindBuffer(GL_ARRAY_BUFFER, impl->streams[a]);
    glVertexAttribPointer(a, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(a);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, impl->index_buffer);
  glBindVertexArray(0);
  if (glGetError() != GL_NO_ERROR) return Error{"OpenGL setup failed"};
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

std::string Renderer::description() const {
  auto text = [](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s != nullptr ? s : "?");
  };
  return text(GL_VENDOR) + " / " + text(GL_RENDERER) + " / " + text(GL_VERSION);
}

void Renderer::setMesh(const HandMesh& mesh) {
  Impl& m = *impl_;
  m.vertex_count = mesh.skin.vertexCount();
  // A mesh without nail coverage is all skin.
  std::vector<float> nail = mesh.skin.nail;
  if (nail.empty()) nail.assign(m.vertex_count, 0.0f);
  HANDSHAPE_ASSERT(nail.size() == m.vertex_count, "nail coverage needs one value per vertex");
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.streams[6]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)),
               nail.data(), GL_STATIC_DRAW);
  for (std::size_t a = 0; a < 6; ++a) {
    glBindBuffer(GL_ARRAY_BUFFER, m.streams[a]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)), nullptr,
                 GL_STREAM_DRAW);
  }
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.skin.triangles.size() * 3 * sizeof(std::uint32_t)),
               mesh.skin.triangles.data(), GL_STATIC_DRAW);
  m.index_count = static_cast<GLsizei>(mesh.skin.triangles.size() * 3);
  glBindVertexArray(0);
}

Result<Image> Renderer::draw(const SkinnedVertices& vertices, const Camera& camera,
                             const RenderStyle& style) {
  Impl& m = *impl_;
  HANDSHAPE_ASSERT(vertices.size() == m.vertex_count, "skinned vertices must match the mesh");
  HANDSHAPE_ASSERT(camera.width > 0 && camera.height > 0, "image size must be positive");
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const int samples = std::clamp(style.samples, 1, static_cast<int>(max_samples));
  if (Status s = m.ensureFramebuffers(camera.width, camera.height, samples); !s)
    return Error{s.error()};

  glBindVertexArray(m.vao);
  const std::array<const std::vector<float>*, 6> data = {
      &vertices.position[0], &vertices.position[1], &vertices.position[2],
      &vertices.normal[0],   &vertices.normal[1],   &vertices.normal[2]};
  for (std::size_t a = 0; a < 6; ++a) {
    glBindBuffer(GL_ARRAY_BUFFER, m.streams[a]);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)),
                    data[a]->data());
  }

  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
  glViewport(0, 0, camera.width, camera.height);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glUseProgram(m.background);
  // The background is drawn in sRGB directly (no lighting).
  glUniform3fv(glGetUniformLocation(m.background, "u_top"), 1, style.background_top.data());
  glUniform3fv(glGetUniformLocation(m.background, "u_bottom"), 1, style.background_bottom.data());
  glBindVertexArray(m.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glUseProgram(m.program);
  const Eigen::Matrix4f view = camera.view.cast<float>();
  const Eigen::Matrix4f projection = camera.projection.cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(m.program, "u_view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(m.program, "u_projection"), 1, GL_FALSE,
                     projection.data());
  auto linear = [](const Eigen::Vector3f& c) {
    return Eigen::Vector3f(look::srgbToLinear(c.x()), look::srgbToLinear(c.y()),
                           look::srgbToLinear(c.z()));
  };
  const Eigen::Vector3f skin = linear(style.skin), nail = linear(style.nail);
  glUniform3fv(glGetUniformLocation(m.program, "u_skin"), 1, skin.data());
  glUniform3fv(glGetUniformLocation(m.program, "u_nail"), 1, nail.data());
  glUniform2f(glGetUniformLocation(m.program, "u_nail_edges"), look::kNailEdgeLow,
              look::kNailEdgeHigh);
  glUniform2f(glGetUniformLocation(m.program, "u_shininess"), look::kSkinShininess,
              look::kNailShininess);
  glUniform2f(glGetUniformLocation(m.program, "u_specular"), look::kSkinSpecular,
              look::kNailSpecular);
  std::array<float, 9> light_dirs{}, light_colors{};
  for (std::size_t i = 0; i < look::kLights.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      light_dirs[3 * i + c] = look::kLights[i].toward_light[c];
      light_colors[3 * i + c] = look::kLights[i].radiance[c];
    }
  glUniform3fv(glGetUniformLocation(m.program, "u_light_dir"), 3, light_dirs.data());
  glUniform3fv(glGetUniformLocation(m.program, "u_light_color"), 3, light_colors.data());
  glUniform3fv(glGetUniformLocation(m.program, "u_sky"), 1, look::kAmbientSky.data());
  glUniform3fv(glGetUniformLocation(m.program, "u_ground"), 1, look::kAmbientGround.data());
  glUniform1f(glGetUniformLocation(m.program, "u_ambient"), look::kAmbientStrength);
  glBindVertexArray(m.vao);
  glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);

  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
  glBlitFramebuffer(0, 0, camera.width, camera.height, 0, 0, camera.width, camera.height,
                    GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
  Image image(camera.width, camera.height, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    return Error{"OpenGL error 0x" + std::to_string(e) + " while rendering"};
  // OpenGL rows run bottom to top; images top to bottom.
  const std::size_t row = 4 * static_cast<std::size_t>(camera.width);
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < camera.height / 2; ++y) {
    std::uint8_t* a = image.pixel(0, y);
    std::uint8_t* b = image.pixel(0, camera.height - 1 - y);
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return image;
}

}  // namespace handshape
