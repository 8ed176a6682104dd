#include "sim/render/renderer.h"

// libOSMesa exports the whole core GL API, so the prototypes are used directly; OSMesa is
// linked before anything else that could provide libGL.
#define GL_GLEXT_PROTOTYPES 1
// clang-format off
#include <GL/osmesa.h>
#include <GL/glext.h>
// clang-format on

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "core/robot/kinematics.h"
#include "sim/render/render_mesh.h"

namespace rehearse::sim {
namespace {

constexpr char kLightingGlsl[] = R"(
uniform vec3 u_light_dir;
uniform vec3 u_eye;
uniform bool u_shadows;
uniform sampler2DShadow u_shadow_map;
uniform mat4 u_light_view_proj;

// Fraction of the key light reaching p (1 = lit): one lookup, which the linear depth-compare
// filter turns into 2x2 percentage-closer filtering. (Four taps cost llvmpipe about 40 % more
// per frame for little visible gain at 640x480.)
float Shadow(vec3 p_world, vec3 n) {
  if (!u_shadows) return 1.0;
  vec4 lp = u_light_view_proj * vec4(p_world + n * 0.004, 1.0);
  vec3 c = lp.xyz / lp.w * 0.5 + 0.5;
  if (c.x <= 0.0 || c.x >= 1.0 || c.y <= 0.0 || c.y >= 1.0 || c.z >= 1.0) return 1.0;
  return texture(u_shadow_map, vec3(c.xy, c.z - 0.0015));
}
)";

constexpr char kMeshVertex[] = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
out vec3 v_p_world;
out vec3 v_n_world;
void main() {
  vec4 p = u_model * vec4(a_position, 1.0);
  v_p_world = p.xyz;
  v_n_world = u_normal_matrix * a_normal;
  gl_Position = u_view_proj * p;
}
)";

constexpr char kMeshFragment[] = R"(
in vec3 v_p_world;
in vec3 v_n_world;
uniform vec4 u_color;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_n_world);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_p_world);
  float lit = Shadow(v_p_world, n);
  // Hemisphere light: warm floor bounce below, cool sky above.
  vec3 ambient = mix(vec3(0.26, 0.24, 0.22), vec3(0.50, 0.54, 0.60), 0.5 + 0.5 * n.z);
  float diffuse = max(dot(n, u_light_dir), 0.0) * lit;
  float fill = 0.18 * max(dot(n, v), 0.0);
  vec3 h = normalize(u_light_dir + v);
  float specular = 0.22 * pow(max(dot(n, h), 0.0), 40.0) * lit;
  vec3 c = u_color.rgb * (ambient + fill + 0.80 * diffuse * vec3(1.0, 0.97, 0.92)) + specular;
  frag_color = vec4(min(c, vec3(1.0)), 1.0);
}
)";

constexpr char kGroundVertex[] = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_proj;
out vec3 v_p_world;
void main() {
  v_p_world = a_position;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
)";

constexpr char kGroundFragment[] = R"(
in vec3 v_p_world;
uniform bool u_grid;
uniform vec3 u_background;
out vec4 frag_color;
// Coverage of grid lines of spacing `cell` (m), about one pixel wide whatever the distance.
float Lines(vec2 p, float cell) {
  vec2 q = p / cell;
  vec2 d = abs(fract(q + 0.5) - 0.5) / max(fwidth(q), vec2(1e-6));
  return 1.0 - min(min(d.x, d.y), 1.0);
}
void main() {
  vec3 c = vec3(0.70, 0.70, 0.68);
  if (u_grid) {
    float line = max(0.35 * Lines(v_p_world.xy, 0.25), Lines(v_p_world.xy, 1.0));
    c = mix(c, vec3(0.42, 0.43, 0.45), line);
  }
  c *= 0.62 + 0.38 * Shadow(v_p_world, vec3(0.0, 0.0, 1.0));
  float fade = smoothstep(8.0, 24.0, length(v_p_world.xy - u_eye.xy));
  frag_color = vec4(mix(c, u_background, fade), 1.0);
}
)";

constexpr char kDepthVertex[] = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_light_view_proj;
void main() { gl_Position = u_light_view_proj * u_model * vec4(a_position, 1.0); }
)";

constexpr char kDepthFragment[] = R"(#version 330 core
void main() {}
)";

// Half edge of the floor square (m); the grid fades out well before its edge.
constexpr float kFloorHalfM = 30.0f;

GLuint CompileShader(GLenum kind, const std::string& source) {
  const GLuint shader = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("renderer: shader does not compile: ") + log);
  }
  return shader;
}

GLuint LinkProgram(const std::string& vertex, const std::string& fragment) {
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("renderer: shader program does not link: ") + log);
  }
  return program;
}

// Uniform locations of one program, looked up once.
struct Program {
  GLuint id = 0;
  std::map<std::string, GLint> locations;

  GLint operator[](const char* name) {
    auto it = locations.find(name);
    if (it == locations.end()) it = locations.emplace(name, glGetUniformLocation(id, name)).first;
    return it->second;
  }
};

struct GpuMesh {
  GLuint vao = 0;
  GLuint vbo = 0;
  GLsizei count = 0;
};

GpuMesh Upload(const std::vector<float>& vertices) {
  GpuMesh mesh;
  glGenVertexArrays(1, &mesh.vao);
  glGenBuffers(1, &mesh.vbo);
  glBindVertexArray(mesh.vao);
  glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
               vertices.data(), GL_STATIC_DRAW);
  constexpr GLsizei kStride = 6 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride,
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  mesh.count = static_cast<GLsizei>(vertices.size() / 6);
  return mesh;
}

void Release(GpuMesh* mesh) {
  glDeleteBuffers(1, &mesh->vbo);
  glDeleteVertexArrays(1, &mesh->vao);
}

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

// A shape to draw: which mesh, its world transform (scale included) and colour.
struct DrawItem {
  const GpuMesh* mesh = nullptr;
  // Closed primitives are drawn with back faces culled (winding flipped when the transform
  // mirrors); meshes from files are drawn two-sided, as their winding is not guaranteed.
  bool cull = false;
  bool mirrored = false;
  Eigen::Matrix4f model;
  Eigen::Matrix3f normal_matrix;
  Eigen::Vector4f rgba;
};

// Orthographic light camera that covers `bounds` seen along -light_dir.
Eigen::Matrix4d LightViewProjection(const Eigen::AlignedBox3d& bounds,
                                    const Eigen::Vector3d& light_dir) {
  const Eigen::Vector3d centre = bounds.center();
  const double radius = 0.5 * bounds.diagonal().norm() + 0.25;
  const Eigen::Vector3d eye = centre + light_dir * (radius + 1.0);
  Camera light;
  light.p_world_eye = eye;
  light.p_world_target = centre;
  light.up_world = Eigen::Vector3d::UnitX();
  const Eigen::Matrix4d view = light.ViewMatrix();
  // Depth range: from the light to well past the floor under the robot.
  const double near_m = 0.05;
  const double far_m = 2 * radius + 1.0 + 4.0;
  Eigen::Matrix4d ortho = Eigen::Matrix4d::Identity();
  ortho(0, 0) = 1.0 / radius;
  ortho(1, 1) = 1.0 / radius;
  ortho(2, 2) = -2.0 / (far_m - near_m);
  ortho(2, 3) = -(far_m + near_m) / (far_m - near_m);
  return ortho * view;
}

}  // namespace

struct Renderer::Impl {
  RenderOptions options;
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer;  // the default framebuffer: rows top to bottom (OSMESA_Y_UP 0)
  Program mesh_program;
  Program ground_program;
  Program depth_program;
  GpuMesh box, cylinder, sphere, ground;
  std::map<const RenderMesh*, GpuMesh> meshes;
  // Keeps the cached meshes alive while their GPU copies are in use.
  std::vector<std::shared_ptr<const RenderMesh>> mesh_owners;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint shadow_fbo = 0, shadow_texture = 0;
  std::string description;
  const Eigen::Vector3d light_dir = Eigen::Vector3d(0.45, 0.35, 1.0).normalized();

  ~Impl() {
    if (context == nullptr) return;
    // Resources go with the context; making it current first keeps Mesa's bookkeeping right.
    if (OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, options.width,
                          options.height) == GL_TRUE) {
      for (auto& [mesh, gpu] : meshes) Release(&gpu);
      for (GpuMesh* m : {&box, &cylinder, &sphere, &ground}) {
        if (m->vao != 0) Release(m);
      }
      glDeleteFramebuffers(1, &shadow_fbo);
      glDeleteTextures(1, &shadow_texture);
      glDeleteFramebuffers(1, &msaa_fbo);
      glDeleteRenderbuffers(1, &msaa_color);
      glDeleteRenderbuffers(1, &msaa_depth);
      glDeleteProgram(mesh_program.id);
      glDeleteProgram(ground_program.id);
      glDeleteProgram(depth_program.id);
    }
    OSMesaDestroyContext(context);
  }

  void MakeCurrent() {
    if (OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, options.width,
                          options.height) != GL_TRUE) {
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);
  }

  const GpuMesh& MeshFor(const core::Geometry& shape) {
    switch (shape.type) {
      case core::ShapeType::kBox:
        return box;
      case core::ShapeType::kCylinder:
        return cylinder;
      case core::ShapeType::kSphere:
        return sphere;
      case core::ShapeType::kMesh:
        break;
    }
    std::shared_ptr<const RenderMesh> mesh = CachedRenderMesh(shape.mesh_path);
    auto it = meshes.find(mesh.get());
    if (it == meshes.end()) {
      it = meshes.emplace(mesh.get(), Upload(mesh->vertices)).first;
      mesh_owners.push_back(std::move(mesh));
    }
    return it->second;
  }

  std::vector<DrawItem> Collect(const std::vector<SceneRobot>& scene) {
    std::vector<DrawItem> items;
    std::vector<Eigen::Isometry3d> X_world_link;
    const Eigen::Vector4f tint(0.90f, 0.10f, 0.08f, 1.0f);
    for (const SceneRobot& robot : scene) {
      const std::vector<int> tinted = TintedLinkIndices(robot);
      const std::vector<int> hidden = HiddenLinkIndices(robot);
      core::ForwardKinematics(*robot.model, robot.X_world_root, robot.q, &X_world_link);
      for (size_t l = 0; l < X_world_link.size(); ++l) {
        if (std::find(hidden.begin(), hidden.end(), static_cast<int>(l)) != hidden.end()) continue;
        const bool is_tinted =
            std::find(tinted.begin(), tinted.end(), static_cast<int>(l)) != tinted.end();
        for (const core::Geometry& shape : robot.model->links()[l].visuals) {
          Eigen::Vector3d scale = Eigen::Vector3d::Ones();
          switch (shape.type) {
            case core::ShapeType::kBox:
              scale = shape.box_size_m;
              break;
            case core::ShapeType::kCylinder:
              scale = Eigen::Vector3d(shape.radius_m, shape.radius_m, shape.length_m);
              break;
            case core::ShapeType::kSphere:
              scale = Eigen::Vector3d::Constant(shape.radius_m);
              break;
            case core::ShapeType::kMesh:
              scale = shape.mesh_scale;
              break;
          }
          const Eigen::Affine3d X = X_world_link[l] * shape.X_link_shape * Eigen::Scaling(scale);
          DrawItem item;
          item.mesh = &MeshFor(shape);
          item.model = ToFloat(X.matrix());
          const Eigen::Matrix3d linear = X.linear();
          item.normal_matrix = linear.determinant() != 0
                                   ? Eigen::Matrix3f(linear.inverse().transpose().cast<float>())
                                   : Eigen::Matrix3f::Identity();
          item.cull = shape.type != core::ShapeType::kMesh;
          item.mirrored = linear.determinant() < 0;
          item.rgba = is_tinted ? tint : Eigen::Vector4f(shape.rgba.cast<float>());
          items.push_back(item);
        }
      }
    }
    return items;
  }

  void SetLighting(Program& program, const Camera& camera, const Eigen::Matrix4f& light_vp,
                   bool use_shadows) {
    glUniform3f(program["u_light_dir"], static_cast<float>(light_dir.x()),
                static_cast<float>(light_dir.y()), static_cast<float>(light_dir.z()));
    glUniform3f(program["u_eye"], static_cast<float>(camera.p_world_eye.x()),
                static_cast<float>(camera.p_world_eye.y()),
                static_cast<float>(camera.p_world_eye.z()));
    glUniform1i(program["u_shadows"], use_shadows ? 1 : 0);
    glUniform1i(program["u_shadow_map"], 0);
    glUniformMatrix4fv(program["u_light_view_proj"], 1, GL_FALSE, light_vp.data());
  }

  void Draw(const std::vector<SceneRobot>& scene, const Camera& camera) {
    const std::vector<DrawItem> items = Collect(scene);
    const Eigen::AlignedBox3d bounds = VisualBounds(scene);
    const bool use_shadows = options.shadows && !items.empty() && !bounds.isEmpty();
    Eigen::Matrix4f light_vp = Eigen::Matrix4f::Identity();

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    if (use_shadows) {
      light_vp = ToFloat(LightViewProjection(bounds, light_dir));
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
      glViewport(0, 0, options.shadow_map_size, options.shadow_map_size);
      glClear(GL_DEPTH_BUFFER_BIT);
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.5f, 2.0f);
      glUseProgram(depth_program.id);
      glUniformMatrix4fv(depth_program["u_light_view_proj"], 1, GL_FALSE, light_vp.data());
      for (const DrawItem& item : items) {
        glUniformMatrix4fv(depth_program["u_model"], 1, GL_FALSE, item.model.data());
        glBindVertexArray(item.mesh->vao);
        glDrawArrays(GL_TRIANGLES, 0, item.mesh->count);
      }
      glDisable(GL_POLYGON_OFFSET_FILL);
    }

    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glViewport(0, 0, options.width, options.height);
    glClearColor(kBackgroundRgb[0] / 255.0f, kBackgroundRgb[1] / 255.0f, kBackgroundRgb[2] / 255.0f,
                 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, shadow_texture);

    const double aspect = static_cast<double>(options.width) / options.height;
    const Eigen::Matrix4f view_proj =
        ToFloat(camera.ProjectionMatrix(aspect) * camera.ViewMatrix());

    glUseProgram(mesh_program.id);
    SetLighting(mesh_program, camera, light_vp, use_shadows);
    glUniformMatrix4fv(mesh_program["u_view_proj"], 1, GL_FALSE, view_proj.data());
    for (const DrawItem& item : items) {
      if (item.cull) {
        glEnable(GL_CULL_FACE);
        glFrontFace(item.mirrored ? GL_CW : GL_CCW);
      } else {
        glDisable(GL_CULL_FACE);
      }
      glUniformMatrix4fv(mesh_program["u_model"], 1, GL_FALSE, item.model.data());
      glUniformMatrix3fv(mesh_program["u_normal_matrix"], 1, GL_FALSE, item.normal_matrix.data());
      glUniform4fv(mesh_program["u_color"], 1, item.rgba.data());
      glBindVertexArray(item.mesh->vao);
      glDrawArrays(GL_TRIANGLES, 0, item.mesh->count);
    }

    glDisable(GL_CULL_FACE);
    // The floor last: the robots hide most of what is behind them, saving floor shading.
    glUseProgram(ground_program.id);
    SetLighting(ground_program, camera, light_vp, use_shadows);
    glUniformMatrix4fv(ground_program["u_view_proj"], 1, GL_FALSE, view_proj.data());
    glUniform1i(ground_program["u_grid"], options.grid ? 1 : 0);
    glUniform3f(ground_program["u_background"], kBackgroundRgb[0] / 255.0f,
                kBackgroundRgb[1] / 255.0f, kBackgroundRgb[2] / 255.0f);
    glBindVertexArray(ground.vao);
    glDrawArrays(GL_TRIANGLES, 0, ground.count);
    glBindVertexArray(0);

    if (msaa_fbo != 0) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glBlitFramebuffer(0, 0, options.width, options.height, 0, 0, options.width, options.height,
                        GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
  }
};

Renderer::Renderer(const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  if (options.width < 1 || options.height < 1 || options.width > 8192 || options.height > 8192) {
    throw std::invalid_argument("renderer: size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " is outside 1x1 .. 8192x8192");
  }
  if (options.msaa_samples != 0 && options.msaa_samples != 2 && options.msaa_samples != 4 &&
      options.msaa_samples != 8) {
    throw std::invalid_argument("renderer: msaa_samples must be 0, 2, 4 or 8, found " +
                                std::to_string(options.msaa_samples));
  }
  if (options.shadow_map_size < 64 || options.shadow_map_size > 8192) {
    throw std::invalid_argument("renderer: shadow_map_size must be in 64 .. 8192, found " +
                                std::to_string(options.shadow_map_size));
  }
  Impl& s = *impl_;
  s.options = options;
  // With multisampling the scene is drawn into an off-screen MSAA target and resolved into
  // the OSMesa buffer, which then needs no depth of its own.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            options.msaa_samples > 0 ? 0 : 24,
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
  s.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (s.context == nullptr) {
    throw std::runtime_error("renderer: OSMesa could not create an OpenGL 3.3 core context");
  }
  s.buffer.resize(static_cast<size_t>(options.width) * static_cast<size_t>(options.height) * 4);
  s.MakeCurrent();
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  if (version == nullptr) {
    throw std::runtime_error(
        "renderer: glGetString returned nothing (is libGL linked before "
        "libOSMesa?)");
  }
  s.description = std::string(version) + ", " + (renderer ? renderer : "?");

  const std::string header = "#version 330 core\n";
  s.mesh_program.id = LinkProgram(kMeshVertex, header + kLightingGlsl + kMeshFragment);
  s.ground_program.id = LinkProgram(kGroundVertex, header + kLightingGlsl + kGroundFragment);
  s.depth_program.id = LinkProgram(kDepthVertex, kDepthFragment);

  s.box = Upload(MakeUnitBox().vertices);
  s.cylinder = Upload(MakeUnitCylinder(32).vertices);
  s.sphere = Upload(MakeUnitSphere(16, 32).vertices);
  const float h = kFloorHalfM;
  s.ground = Upload({-h, -h, 0, 0, 0, 1, h, -h, 0, 0, 0, 1, h,  h, 0, 0, 0, 1,
                     -h, -h, 0, 0, 0, 1, h, h,  0, 0, 0, 1, -h, h, 0, 0, 0, 1});

  if (options.msaa_samples > 0) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const GLsizei samples = std::min<GLsizei>(options.msaa_samples, max_samples);
    glGenFramebuffers(1, &s.msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, s.msaa_fbo);
    glGenRenderbuffers(1, &s.msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, s.msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, options.width,
                                     options.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, s.msaa_color);
    glGenRenderbuffers(1, &s.msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, s.msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, options.width,
                                     options.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, s.msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("renderer: the multisample framebuffer is incomplete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  // The shadow map exists even when shadows are off, so the sampler is always bound to a
  // depth texture.
  glGenTextures(1, &s.shadow_texture);
  glBindTexture(GL_TEXTURE_2D, s.shadow_texture);
  const GLsizei shadow_size = options.shadows ? options.shadow_map_size : 1;
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, shadow_size, shadow_size, 0,
               GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &s.shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, s.shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, s.shadow_texture, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (options.shadows && glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: the shadow framebuffer is incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    throw std::runtime_error("renderer: GL error " + std::to_string(error) + " during setup");
  }
}

Renderer::~Renderer() = default;

void Renderer::Render(const std::vector<SceneRobot>& scene, const Camera& camera,
                      const FrameOverlay& overlay, Image* image) {
  impl_->MakeCurrent();
  impl_->Draw(scene, camera);
  image->width = impl_->options.width;
  image->height = impl_->options.height;
  image->rgba = impl_->buffer;
  DrawOverlay(overlay, image);
}

Image Renderer::Render(const std::vector<SceneRobot>& scene, const Camera& camera,
                       const FrameOverlay& overlay) {
  Image image;
  Render(scene, camera, overlay, &image);
  return image;
}

const RenderOptions& Renderer::options() const { return impl_->options; }

std::string Renderer::gl_description() const { return impl_->description; }

}  // namespace rehearse::sim
