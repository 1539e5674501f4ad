#include "batched_faces.h"

#include <EGL/egl.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>

namespace forager {
namespace {

constexpr float kPi = 3.14159265358979323846f;
// Per vertex of the frame: world position, world normal (not unit), rgba, emission /
// specular / shininess, texture coordinates (s, t; 0 for an untextured geom).
constexpr int kVertexFloats = 3 + 3 + 4 + 3 + 2;
constexpr int kMaxLights = 8;  // as OpenGL's fixed function

// The vertex stage: OpenGL's fixed-function lighting per vertex (see batched_faces.h). Two
// variants: SPECULAR 1 is the whole model; SPECULAR 0, for lights without specular colour (the
// scenes' headlight), sums the ambient terms beforehand and has no branch: the lighting is most
// of the vertex stage's cost on llvmpipe.
const char* const kVertexShader = R"(
layout(location = 0) in vec3 position;  // world frame
layout(location = 1) in vec3 normal;    // world frame, not unit
layout(location = 2) in vec4 rgba;
layout(location = 3) in vec3 material;  // emission, specular, shininess (0-128)
layout(location = 4) in vec2 texcoord;
uniform mat4 view_proj;
uniform vec3 eye;
uniform int nlight;
uniform vec3 light_dir[8];  // unit, towards the light
uniform vec3 light_ambient[8];
uniform vec3 light_diffuse[8];
uniform vec3 light_specular[8];
uniform float global_ambient;
uniform vec3 ambient;       // global ambient + every light's ambient (SPECULAR 0)
out vec4 colour;
out vec2 st;
void main() {
  st = texcoord;
  vec3 n = normalize(normal);
#if SPECULAR
  vec3 c = (material.x + global_ambient) * rgba.rgb;
  for (int i = 0; i < nlight; ++i) {
    c += light_ambient[i] * rgba.rgb;
    float nl = dot(n, light_dir[i]);
    if (nl > 0.0) {
      c += nl * light_diffuse[i] * rgba.rgb;
      if (material.y > 0.0) {
        float nh = max(dot(n, normalize(light_dir[i] + normalize(eye - position))), 0.0);
        c += pow(nh, material.z) * material.y * light_specular[i];
      }
    }
  }
  colour = vec4(clamp(c, 0.0, 1.0), rgba.a);
#else
  vec3 d = vec3(0.0);
  for (int i = 0; i < nlight; ++i) d += max(dot(n, light_dir[i]), 0.0) * light_diffuse[i];
  colour = vec4(clamp((material.x + ambient + d) * rgba.rgb, 0.0, 1.0), rgba.a);
#endif
  gl_Position = view_proj * vec4(position, 1.0);
}
)";

const char* const kFragmentShader = R"(#version 330 core
in vec4 colour;
layout(location = 0) out vec4 frag;
void main() { frag = colour; }
)";

// A textured geom's: GL_MODULATE, as mjr_render sets the texture environment, the lit colour
// times the texel. A program of its own, made only for a scene with textures.
const char* const kTexturedFragmentShader = R"(#version 330 core
in vec4 colour;
in vec2 st;
uniform sampler2D tex;
layout(location = 0) out vec4 frag;
void main() { frag = colour * texture(tex, st); }
)";

// Unit meshes as indexed triangles, 6 floats a vertex (position, normal), as MuJoCo's render
// context builds its display lists (render_context.c: makeBuiltin, sphere, cylinder, disk,
// makePlane). Vertices with the same position and normal are shared, so that a frame's
// transformed vertices are few: a cylinder's quads share most of their corners.
struct MeshBuilder {
  std::vector<float>* vertices;
  std::vector<uint32_t>* indices;
  std::map<std::array<float, 6>, uint32_t> seen;
  void Vertex(const float v[3], const float n[3]) {
    const std::array<float, 6> key = {v[0], v[1], v[2], n[0], n[1], n[2]};
    auto [it, added] = seen.emplace(key, static_cast<uint32_t>(vertices->size() / 6));
    if (added) vertices->insert(vertices->end(), key.begin(), key.end());
    indices->push_back(it->second);
  }
  void Triangle(const float* v1, const float* n1, const float* v2, const float* n2,
                const float* v3, const float* n3) {
    Vertex(v1, n1);
    Vertex(v2, n2);
    Vertex(v3, n3);
  }
  // A GL_QUADS quad in its vertex order (counter-clockwise seen from the front).
  void Quad(const float* v1, const float* n1, const float* v2, const float* n2, const float* v3,
            const float* n3, const float* v4, const float* n4) {
    Triangle(v1, n1, v2, n2, v4, n4);
    Triangle(v2, n2, v3, n3, v4, n4);
  }
};

void Box(MeshBuilder* b) {
  // numquads 1 (the camera's fast mode): one quad a side.
  struct Side {
    float n[3];
    float v[4][3];
  };
  const Side sides[6] = {
      {{0, 0, 1}, {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}},
      {{0, 0, -1}, {{-1, 1, -1}, {1, 1, -1}, {1, -1, -1}, {-1, -1, -1}}},
      {{1, 0, 0}, {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}},
      {{-1, 0, 0}, {{-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, -1}}},
      {{0, -1, 0}, {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}}},
      {{0, 1, 0}, {{-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}}},
  };
  for (const Side& s : sides) b->Quad(s.v[0], s.n, s.v[1], s.n, s.v[2], s.n, s.v[3], s.n);
}

float Azimuth(int j, int slices) { return (2.0f * kPi * static_cast<float>(j)) / slices; }

// A disk at z = sign (+1 top, -1 bottom) of `stacks` rings, the innermost a fan.
void Disk(MeshBuilder* b, int sign, int slices, int stacks) {
  const float n[3] = {0, 0, static_cast<float>(sign)};
  const auto at = [&](float* v, float az, float r) {
    v[0] = std::cos(az) * r;
    v[1] = std::sin(az) * r;
    v[2] = static_cast<float>(sign);
  };
  float v1[3], v2[3], v3[3], v4[3];
  const float r1 = 1.0f / stacks;
  for (int j = 0; j < slices; ++j) {
    at(v1, Azimuth(j, slices), r1);
    at(v2, Azimuth(j + 1, slices), r1);
    const float c[3] = {0, 0, static_cast<float>(sign)};
    if (sign > 0) {
      b->Triangle(v1, n, v2, n, c, n);
    } else {
      b->Triangle(c, n, v2, n, v1, n);
    }
  }
  for (int i = 0; i < stacks - 1; ++i) {
    const float ra = (i + 1) / static_cast<float>(stacks), rb = (i + 2) / static_cast<float>(stacks);
    for (int j = 0; j < slices; ++j) {
      at(v1, Azimuth(j, slices), rb);
      at(v2, Azimuth(j + 1, slices), rb);
      at(v3, Azimuth(j + 1, slices), ra);
      at(v4, Azimuth(j, slices), ra);
      if (sign > 0) {
        b->Quad(v1, n, v2, n, v3, n, v4, n);
      } else {
        b->Quad(v4, n, v3, n, v2, n, v1, n);
      }
    }
  }
}

// The closed cylinder: bottom disk, side from z = -1 to 1 in `stacks` rings, top disk.
void Cylinder(MeshBuilder* b, int slices, int stacks) {
  Disk(b, -1, slices, stacks / 2);
  const auto at = [](float* v, float* n, float az, float h) {
    v[0] = std::cos(az);
    v[1] = std::sin(az);
    v[2] = h;
    const float r = std::sqrt(v[0] * v[0] + v[1] * v[1]);
    n[0] = v[0] / r;
    n[1] = v[1] / r;
    n[2] = 0;
  };
  // MuJoCo's side has `stacks` rings of quads; their normals are radial, the same up the side,
  // so one ring of quads from z = -1 to 1 is the same surface with the same shading (Gouraud
  // along a line of equal vertex colours) in a third fewer triangles.
  (void)stacks;
  float v1[3], v2[3], v3[3], v4[3], n1[3], n2[3], n3[3], n4[3];
  for (int i = 0; i < 1; ++i) {
    const float h1 = -1, h2 = 1;
    for (int j = 0; j < slices; ++j) {
      at(v1, n1, Azimuth(j, slices), h1);
      at(v2, n2, Azimuth(j + 1, slices), h1);
      at(v3, n3, Azimuth(j + 1, slices), h2);
      at(v4, n4, Azimuth(j, slices), h2);
      b->Quad(v1, n1, v2, n2, v3, n3, v4, n4);
    }
  }
  Disk(b, +1, slices, stacks / 2);
}

// The unit sphere: fans at the poles, rings of quads between.
void Sphere(MeshBuilder* b, int slices, int stacks) {
  const auto at = [](float* v, float* n, float az, float el) {
    v[0] = std::cos(az) * std::cos(el);
    v[1] = std::sin(az) * std::cos(el);
    v[2] = std::sin(el);
    std::memcpy(n, v, 3 * sizeof(float));
  };
  const int half = stacks / 2;
  float v1[3], v2[3], v3[3], v4[3], n1[3], n2[3], n3[3], n4[3];
  for (int sign = -1; sign <= 1; sign += 2) {
    const float el = (0.5f * kPi * sign * (half - 1)) / half;
    for (int j = 0; j < slices; ++j) {
      at(v1, n1, Azimuth(j, slices), el);
      at(v2, n2, Azimuth(j + 1, slices), el);
      const float pole[3] = {0, 0, static_cast<float>(sign)};
      if (sign > 0) {
        b->Triangle(v1, n1, v2, n2, pole, pole);
      } else {
        b->Triangle(pole, pole, v2, n2, v1, n1);
      }
    }
  }
  for (int sign = -1; sign <= 1; sign += 2) {
    for (int i = 0; i < half - 1; ++i) {
      const float el1 = (0.5f * kPi * sign * i) / half;
      const float el2 = (0.5f * kPi * sign * (i + 1)) / half;
      for (int j = 0; j < slices; ++j) {
        at(v1, n1, Azimuth(j, slices), el1);
        at(v2, n2, Azimuth(j + 1, slices), el1);
        at(v3, n3, Azimuth(j + 1, slices), el2);
        at(v4, n4, Azimuth(j, slices), el2);
        if (sign > 0) {
          b->Quad(v1, n1, v2, n2, v3, n3, v4, n4);
        } else {
          b->Quad(v4, n4, v3, n3, v2, n2, v1, n1);
        }
      }
    }
  }
}

// A grid of quads in z = 0 facing +z, between consecutive lines of `x` and of `y`.
void Grid(MeshBuilder* b, const std::vector<double>& x, const std::vector<double>& y) {
  const float n[3] = {0, 0, 1};
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    for (size_t j = 0; j + 1 < y.size(); ++j) {
      const float x0 = static_cast<float>(x[i]), x1 = static_cast<float>(x[i + 1]);
      const float y0 = static_cast<float>(y[j]), y1 = static_cast<float>(y[j + 1]);
      const float v[4][3] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
      b->Quad(v[0], n, v[1], n, v[2], n, v[3], n);
    }
  }
}

// Column-major 4x4 product a * b.
void Mul4(const double* a, const double* b, double* out) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[4 * k + r] * b[4 * c + k];
      out[4 * c + r] = s;
    }
  }
}

bool IsBehind(const float* eye, const mjvGeom& g) {
  return (eye[0] - g.pos[0]) * g.mat[2] + (eye[1] - g.pos[1]) * g.mat[5] +
             (eye[2] - g.pos[2]) * g.mat[8] <
         0.0f;
}

}  // namespace

// OpenGL 2.0-3.3 entry points, looked up through EGL.
struct BatchedFaces::Gl {
  PFNGLCREATESHADERPROC create_shader = nullptr;
  PFNGLSHADERSOURCEPROC shader_source = nullptr;
  PFNGLCOMPILESHADERPROC compile_shader = nullptr;
  PFNGLGETSHADERIVPROC get_shader_iv = nullptr;
  PFNGLGETSHADERINFOLOGPROC get_shader_info_log = nullptr;
  PFNGLDELETESHADERPROC delete_shader = nullptr;
  PFNGLCREATEPROGRAMPROC create_program = nullptr;
  PFNGLATTACHSHADERPROC attach_shader = nullptr;
  PFNGLLINKPROGRAMPROC link_program = nullptr;
  PFNGLGETPROGRAMIVPROC get_program_iv = nullptr;
  PFNGLGETPROGRAMINFOLOGPROC get_program_info_log = nullptr;
  PFNGLDELETEPROGRAMPROC delete_program = nullptr;
  PFNGLUSEPROGRAMPROC use_program = nullptr;
  PFNGLGETUNIFORMLOCATIONPROC get_uniform_location = nullptr;
  PFNGLUNIFORMMATRIX4FVPROC uniform_matrix4fv = nullptr;
  PFNGLUNIFORM3FVPROC uniform3fv = nullptr;
  PFNGLUNIFORM1IPROC uniform1i = nullptr;
  PFNGLUNIFORM1FPROC uniform1f = nullptr;
  PFNGLGENVERTEXARRAYSPROC gen_vertex_arrays = nullptr;
  PFNGLBINDVERTEXARRAYPROC bind_vertex_array = nullptr;
  PFNGLDELETEVERTEXARRAYSPROC delete_vertex_arrays = nullptr;
  PFNGLGENBUFFERSPROC gen_buffers = nullptr;
  PFNGLBINDBUFFERPROC bind_buffer = nullptr;
  PFNGLBUFFERDATAPROC buffer_data = nullptr;
  PFNGLDELETEBUFFERSPROC delete_buffers = nullptr;
  PFNGLVERTEXATTRIBPOINTERPROC vertex_attrib_pointer = nullptr;
  PFNGLENABLEVERTEXATTRIBARRAYPROC enable_vertex_attrib_array = nullptr;
  PFNGLACTIVETEXTUREPROC active_texture = nullptr;

  template <typename F>
  bool Get(const char* name, F* f, std::string* missing) {
    *f = reinterpret_cast<F>(eglGetProcAddress(name));
    if (*f == nullptr && missing->empty()) *missing = name;
    return *f != nullptr;
  }
  bool Load(std::string* missing) {
    Get("glCreateShader", &create_shader, missing);
    Get("glShaderSource", &shader_source, missing);
    Get("glCompileShader", &compile_shader, missing);
    Get("glGetShaderiv", &get_shader_iv, missing);
    Get("glGetShaderInfoLog", &get_shader_info_log, missing);
    Get("glDeleteShader", &delete_shader, missing);
    Get("glCreateProgram", &create_program, missing);
    Get("glAttachShader", &attach_shader, missing);
    Get("glLinkProgram", &link_program, missing);
    Get("glGetProgramiv", &get_program_iv, missing);
    Get("glGetProgramInfoLog", &get_program_info_log, missing);
    Get("glDeleteProgram", &delete_program, missing);
    Get("glUseProgram", &use_program, missing);
    Get("glGetUniformLocation", &get_uniform_location, missing);
    Get("glUniformMatrix4fv", &uniform_matrix4fv, missing);
    Get("glUniform3fv", &uniform3fv, missing);
    Get("glUniform1i", &uniform1i, missing);
    Get("glUniform1f", &uniform1f, missing);
    Get("glGenVertexArrays", &gen_vertex_arrays, missing);
    Get("glBindVertexArray", &bind_vertex_array, missing);
    Get("glDeleteVertexArrays", &delete_vertex_arrays, missing);
    Get("glGenBuffers", &gen_buffers, missing);
    Get("glBindBuffer", &bind_buffer, missing);
    Get("glBufferData", &buffer_data, missing);
    Get("glDeleteBuffers", &delete_buffers, missing);
    Get("glVertexAttribPointer", &vertex_attrib_pointer, missing);
    Get("glEnableVertexAttribArray", &enable_vertex_attrib_array, missing);
    Get("glActiveTexture", &active_texture, missing);
    return missing->empty();
  }

  unsigned Compile(GLenum type, const char* source, std::string* error) {
    const GLuint s = create_shader(type);
    shader_source(s, 1, &source, nullptr);
    compile_shader(s);
    GLint ok = 0;
    get_shader_iv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {0};
      get_shader_info_log(s, sizeof(log), nullptr, log);
      *error = std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
               " shader does not compile: " + log;
      delete_shader(s);
      return 0;
    }
    return s;
  }
};

BatchedFaces::Shape BatchedFaces::ShapeOf(int geom_type) {
  switch (geom_type) {
    case mjGEOM_BOX:
      return kBox;
    case mjGEOM_CYLINDER:
      return kCylinder;
    case mjGEOM_SPHERE:
    case mjGEOM_ELLIPSOID:
      return kSphere;
    case mjGEOM_PLANE:
      return kPlane;
    default:
      return kUnsupported;
  }
}

std::vector<BatchedFaces::PlaneGrid> BatchedFaces::PlaneGridsOf(const mjModel* m) {
  std::vector<PlaneGrid> grids;
  for (int i = 0; i < m->ngeom; ++i) {
    if (m->geom_type[i] != mjGEOM_PLANE) continue;
    PlaneGrid grid;
    std::vector<double>* lines[2] = {&grid.x, &grid.y};
    for (int k = 0; k < 2; ++k) {
      const double sz = m->geom_size[3 * i + k];
      if (!(sz > 0)) {
        grid = PlaneGrid{};  // an infinite side: not drawn here
        break;
      }
      // Grid spacing at least sz / (mjMAXPLANEGRID - 2), an even number of cells, padding
      // cells at both edges.
      const double spacing = std::max(m->geom_size[3 * i + 2], sz / (mjMAXPLANEGRID - 2));
      int cells = static_cast<int>(std::floor(sz / std::max(mjMINVAL, spacing)));
      cells -= cells % 2;
      const double pad = sz - cells * spacing;
      cells += 2;
      for (int x = 0; x < cells; ++x) {
        double left, right;
        if (x == 0) {
          left = -sz;
          right = left + pad;
        } else {
          left = -sz + pad + (x - 1) * spacing * 2;
          right = left + (x == cells - 1 ? pad : spacing * 2);
        }
        if (x == 0) lines[k]->push_back(left);
        lines[k]->push_back(std::max(left, right));
      }
    }
    grids.push_back(grid);
  }
  return grids;
}

bool BatchedFaces::MakeProgram(int specular, bool textured, std::string* error) {
  Gl& gl = *gl_;
  Program& p = programs_[specular + (textured ? 2 : 0)];
  const std::string source = std::string("#version 330 core\n#define SPECULAR ") +
                             (specular ? "1" : "0") + "\n" + kVertexShader;
  const unsigned vs = gl.Compile(GL_VERTEX_SHADER, source.c_str(), error);
  if (!vs) return false;
  const unsigned fs =
      gl.Compile(GL_FRAGMENT_SHADER, textured ? kTexturedFragmentShader : kFragmentShader, error);
  if (!fs) {
    gl.delete_shader(vs);
    return false;
  }
  p.id = gl.create_program();
  gl.attach_shader(p.id, vs);
  gl.attach_shader(p.id, fs);
  gl.link_program(p.id);
  gl.delete_shader(vs);
  gl.delete_shader(fs);
  GLint linked = 0;
  gl.get_program_iv(p.id, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[1024] = {0};
    gl.get_program_info_log(p.id, sizeof(log), nullptr, log);
    *error = std::string("shader program does not link: ") + log;
    gl.delete_program(p.id);
    p.id = 0;
    return false;
  }
  const auto uniform = [&](const char* name) { return gl.get_uniform_location(p.id, name); };
  p.view_proj = uniform("view_proj");
  p.eye = uniform("eye");
  p.nlight = uniform("nlight");
  p.light_dir = uniform("light_dir");
  p.light_ambient = uniform("light_ambient");
  p.light_diffuse = uniform("light_diffuse");
  p.light_specular = uniform("light_specular");
  p.global_ambient = uniform("global_ambient");
  p.ambient = uniform("ambient");
  p.tex = uniform("tex");
  return true;
}

std::unique_ptr<BatchedFaces> BatchedFaces::Create(int slices, int stacks,
                                                   const std::vector<PlaneGrid>& planes,
                                                   std::string* error) {
  std::unique_ptr<BatchedFaces> b(new BatchedFaces());
  b->gl_ = std::make_unique<Gl>();
  Gl& gl = *b->gl_;
  std::string missing;
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (version == nullptr || std::atof(version) < 3.3) {
    *error = std::string("OpenGL 3.3 is needed, the context has ") + (version ? version : "none");
    return nullptr;
  }
  if (!gl.Load(&missing)) {
    *error = "OpenGL entry point " + missing + " not found";
    return nullptr;
  }
  for (int specular = 0; specular < 2; ++specular) {
    if (!b->MakeProgram(specular, /*textured=*/false, error)) return nullptr;
  }

  // The meshes, each with its own vertices (indices from 0).
  const int meshes = kShapeCount + static_cast<int>(planes.size());
  b->mesh_indices_.resize(meshes);
  for (int s = 0; s < meshes; ++s) {
    std::vector<float> vertices;
    MeshBuilder builder{&vertices, &b->mesh_indices_[s], {}};
    switch (s) {
      case kBox:
        Box(&builder);
        break;
      case kCylinder:
        Cylinder(&builder, slices, stacks);
        break;
      case kSphere:
        Sphere(&builder, slices, stacks);
        break;
      case kPlane:  // a plane without a model grid: one quad, scaled by its size
        Grid(&builder, {-1, 1}, {-1, 1});
        break;
      default:
        Grid(&builder, planes[s - kShapeCount].x, planes[s - kShapeCount].y);
        b->plane_finite_.push_back(!planes[s - kShapeCount].x.empty());
        break;
    }
    b->mesh_first_vertex_.push_back(static_cast<int>(b->mesh_vertices_.size() / 6));
    b->mesh_vertex_count_.push_back(static_cast<int>(vertices.size() / 6));
    b->mesh_vertices_.insert(b->mesh_vertices_.end(), vertices.begin(), vertices.end());
  }
  gl.gen_vertex_arrays(1, &b->vao_);
  gl.bind_vertex_array(b->vao_);
  gl.gen_buffers(1, &b->vbo_);
  gl.gen_buffers(1, &b->ibo_);
  gl.bind_buffer(GL_ARRAY_BUFFER, b->vbo_);
  gl.bind_buffer(GL_ELEMENT_ARRAY_BUFFER, b->ibo_);
  const GLsizei stride = kVertexFloats * sizeof(float);
  const int sizes[5] = {3, 3, 4, 3, 2};
  const int offsets[5] = {0, 3, 6, 10, 13};
  for (int a = 0; a < 5; ++a) {
    gl.vertex_attrib_pointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride,
                             reinterpret_cast<const void*>(offsets[a] * sizeof(float)));
    gl.enable_vertex_attrib_array(a);
  }
  gl.bind_vertex_array(0);
  gl.bind_buffer(GL_ARRAY_BUFFER, 0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    std::ostringstream msg;
    msg << "setting up the batched faces failed: GL error 0x" << std::hex << e;
    *error = msg.str();
    return nullptr;
  }
  return b;
}

BatchedFaces::~BatchedFaces() {
  if (!gl_ || !gl_->delete_buffers) return;
  if (vbo_) gl_->delete_buffers(1, &vbo_);
  if (ibo_) gl_->delete_buffers(1, &ibo_);
  if (vao_) gl_->delete_vertex_arrays(1, &vao_);
  for (const Program& p : programs_) {
    if (p.id) gl_->delete_program(p.id);
  }
}

int BatchedFaces::MeshOf(const mjvGeom& g) const {
  const Shape shape = ShapeOf(g.type);
  if (shape == kPlane && g.dataid >= 0) return kShapeCount + g.dataid;
  return shape;
}

bool BatchedFaces::Textured(const mjvGeom& g, const mjrContext& con) {
  return g.texid >= 0 && con.ntexture > 0;
}

bool BatchedFaces::Supported(const mjvScene& scn, const mjrContext& con, const float* eyes,
                             int neyes, std::string* why) const {
  std::ostringstream msg;
  const mjtByte* f = scn.flags;
  if (f[mjRND_SHADOW] || f[mjRND_WIREFRAME] || f[mjRND_REFLECTION] || f[mjRND_FOG] ||
      f[mjRND_HAZE] || f[mjRND_SEGMENT] || f[mjRND_SKYBOX] || !f[mjRND_CULL_FACE] ||
      scn.stereo != mjSTEREO_NONE || scn.enabletransform) {
    *why = "a render flag other than the camera's fast mode is on";
    return false;
  }
  if (scn.nlight > kMaxLights) {
    msg << scn.nlight << " lights, more than " << kMaxLights;
    *why = msg.str();
    return false;
  }
  for (int i = 0; i < scn.nlight; ++i) {
    if (!scn.lights[i].directional) {
      msg << "light " << i << " is a spot light";
      *why = msg.str();
      return false;
    }
  }
  for (int i = 0; i < scn.ngeom; ++i) {
    const mjvGeom& g = scn.geoms[i];
    const char* problem = nullptr;
    if (ShapeOf(g.type) == kUnsupported) {
      problem = "is of a type it does not draw";
    } else if (Textured(g, con) && (g.type != mjGEOM_BOX || g.texcoord || g.texid >= con.ntexture ||
                                    con.textureType[g.texid] != mjTEXTURE_2D)) {
      problem = "is textured, and not a box with a 2D texture";
    } else if (g.type == mjGEOM_PLANE && g.dataid >= 0 &&
               (g.dataid >= static_cast<int>(plane_finite_.size()) || !plane_finite_[g.dataid])) {
      problem = "is an infinite plane (or one of another model)";
    } else if (g.type == mjGEOM_PLANE && g.dataid < 0 && !(g.size[0] > 0 && g.size[1] > 0)) {
      problem = "is an infinite plane";
    }
    for (int e = 0; e < neyes && problem == nullptr && g.type == mjGEOM_PLANE; ++e) {
      if (IsBehind(eyes + 3 * e, g)) problem = "is a plane seen from behind";
    }
    if (problem) {
      msg << "geom " << i << " (type " << g.type << ", object " << g.objid << ") " << problem;
      *why = msg.str();
      return false;
    }
  }
  return true;
}

void BatchedFaces::Begin(const mjvScene& scn, const mjrContext& con) {
  geoms_ = scn.geoms;
  con_ = &con;
  segments_.clear();
  geom_base_.assign(scn.ngeom, -1);
  vertices_.clear();
  indices_.clear();
  faces_.clear();
  nlight_ = scn.nlight;
  global_ambient_ = scn.nlight ? 0.0f : 0.3f;
  for (int i = 0; i < nlight_; ++i) {
    const mjvLight& l = scn.lights[i];
    is_headlight_[i] = l.headlight;
    const float norm = std::sqrt(l.dir[0] * l.dir[0] + l.dir[1] * l.dir[1] + l.dir[2] * l.dir[2]);
    for (int k = 0; k < 3; ++k) {
      light_dir_[3 * i + k] = norm > 0 ? -l.dir[k] / norm : 0;
      light_ambient_[3 * i + k] = l.ambient[k];
      light_diffuse_[3 * i + k] = l.diffuse[k];
      light_specular_[3 * i + k] = l.specular[k];
    }
  }
}

void BatchedFaces::AddFace(const int* geoms, int count, const mjvGLCamera& cam,
                           const float* headlight_dir, int width, int height, int left,
                           int bottom) {
  Face face;
  face.width = width;
  face.height = height;
  face.left = left;
  face.bottom = bottom;
  std::memcpy(face.eye, cam.pos, sizeof(face.eye));
  std::memcpy(face.headlight, headlight_dir, sizeof(face.headlight));

  // Projection: glFrustum with the width that matches the viewport's aspect (mjr_render's
  // setView), then gluLookAt (mjr_lookAt). Column-major, in double, then to float.
  const double halfwidth =
      0.5 * width / height * (static_cast<double>(cam.frustum_top) - cam.frustum_bottom);
  const double l = cam.frustum_center - halfwidth, r = cam.frustum_center + halfwidth;
  const double b = cam.frustum_bottom, t = cam.frustum_top;
  const double n = cam.frustum_near, fa = cam.frustum_far;
  const double proj[16] = {2 * n / (r - l), 0, 0, 0,
                           0, 2 * n / (t - b), 0, 0,
                           (r + l) / (r - l), (t + b) / (t - b), -(fa + n) / (fa - n), -1,
                           0, 0, -2 * fa * n / (fa - n), 0};
  double fw[3] = {cam.forward[0], cam.forward[1], cam.forward[2]};
  const double fn = std::sqrt(fw[0] * fw[0] + fw[1] * fw[1] + fw[2] * fw[2]);
  for (double& x : fw) x /= fn;
  const double up[3] = {cam.up[0], cam.up[1], cam.up[2]};
  double s[3] = {fw[1] * up[2] - fw[2] * up[1], fw[2] * up[0] - fw[0] * up[2],
                 fw[0] * up[1] - fw[1] * up[0]};
  const double sn = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (double& x : s) x /= sn;
  const double u[3] = {s[1] * fw[2] - s[2] * fw[1], s[2] * fw[0] - s[0] * fw[2],
                       s[0] * fw[1] - s[1] * fw[0]};
  const double e[3] = {cam.pos[0], cam.pos[1], cam.pos[2]};
  const double view[16] = {s[0], u[0], -fw[0], 0,
                           s[1], u[1], -fw[1], 0,
                           s[2], u[2], -fw[2], 0,
                           -(s[0] * e[0] + s[1] * e[1] + s[2] * e[2]),
                           -(u[0] * e[0] + u[1] * e[1] + u[2] * e[2]),
                           fw[0] * e[0] + fw[1] * e[1] + fw[2] * e[2], 1};
  double vp[16];
  Mul4(proj, view, vp);
  for (int i = 0; i < 16; ++i) face.view_proj[i] = static_cast<float>(vp[i]);

  // The face's geoms in mjr_render's drawing order (which wins a depth tie), in runs of one
  // texture (or none) and blending each: the opaque geoms in the scene's order, then the
  // transparent ones (rgba alpha < 0.995) sorted by their distance to the eye less their
  // bounding radius, nearest first, and again farthest first (mjr_render: "front to back",
  // then "back to front"), blended, without depth writes.
  face.first_segment = static_cast<int>(segments_.size());
  transparent_.clear();
  for (int k = 0; k < count; ++k) {
    const int i = geoms[k];
    if (ShapeOf(geoms_[i].type) == kUnsupported) continue;
    if (IsTransparent(geoms_[i])) {
      transparent_.push_back(i);
    } else {
      AddGeom(i, cam, &face, false);
    }
  }
  if (!transparent_.empty()) {
    std::vector<std::pair<float, int>>& order = transparent_order_;
    order.clear();
    for (int i : transparent_) {
      const mjvGeom& g = geoms_[i];
      const float dx = g.pos[0] - cam.pos[0], dy = g.pos[1] - cam.pos[1],
                  dz = g.pos[2] - cam.pos[2];
      order.push_back({std::sqrt(dx * dx + dy * dy + dz * dz) - g.modelrbound, i});
    }
    std::sort(order.begin(), order.end());
    for (const auto& [dist, i] : order) AddGeom(i, cam, &face, true);
    for (auto it = order.rbegin(); it != order.rend(); ++it) AddGeom(it->second, cam, &face, true);
  }
  face.segments = static_cast<int>(segments_.size()) - face.first_segment;
  faces_.push_back(face);
}

bool BatchedFaces::IsTransparent(const mjvGeom& g) { return g.rgba[3] < 0.995f; }

void BatchedFaces::AddGeom(int i, const mjvGLCamera& cam, Face* face, bool blend) {
  const uint32_t base = static_cast<uint32_t>(WorldVertices(i));
  // Only the triangles that face the eye and are not wholly outside one side of the
  // frustum: OpenGL would drop the others after shading, clipping and setting them up,
  // which is most of what a face costs llvmpipe.
  const int mesh_id = MeshOf(geoms_[i]);
  const int nv = mesh_vertex_count_[mesh_id];
  outcodes_.resize(nv);
  for (int v = 0; v < nv; ++v) {
    const float* p = vertices_.data() + kVertexFloats * (base + v);
    const float* m = face->view_proj;
    const float x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
    const float y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
    const float z = m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14];
    const float w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
    outcodes_[v] = (x < -w) | (x > w) << 1 | (y < -w) << 2 | (y > w) << 3 | (z < -w) << 4;
  }
  const std::vector<uint32_t>& mesh = mesh_indices_[mesh_id];
  const int start = static_cast<int>(indices_.size());
  for (size_t t = 0; t + 2 < mesh.size(); t += 3) {
    if (outcodes_[mesh[t]] & outcodes_[mesh[t + 1]] & outcodes_[mesh[t + 2]]) continue;
    const float* p0 = vertices_.data() + kVertexFloats * (base + mesh[t]);
    const float* p1 = vertices_.data() + kVertexFloats * (base + mesh[t + 1]);
    const float* p2 = vertices_.data() + kVertexFloats * (base + mesh[t + 2]);
    const float a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const float b[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const float e[3] = {cam.pos[0] - p0[0], cam.pos[1] - p0[1], cam.pos[2] - p0[2]};
    const float facing = e[0] * (a[1] * b[2] - a[2] * b[1]) + e[1] * (a[2] * b[0] - a[0] * b[2]) +
                         e[2] * (a[0] * b[1] - a[1] * b[0]);
    if (!(facing > 0)) continue;
    indices_.insert(indices_.end(), {base + mesh[t], base + mesh[t + 1], base + mesh[t + 2]});
  }
  const int end = static_cast<int>(indices_.size());
  if (end == start) return;
  const int tex = Textured(geoms_[i], *con_) ? geoms_[i].texid : -1;
  if (static_cast<int>(segments_.size()) > face->first_segment && segments_.back().texid == tex &&
      segments_.back().blend == blend && segments_.back().first + segments_.back().count == start) {
    segments_.back().count = end - segments_.back().first;
  } else {
    segments_.push_back(Segment{start, end - start, tex, blend});
  }
}

int BatchedFaces::WorldVertices(int i) {
  if (geom_base_[i] >= 0) return geom_base_[i];
  const mjvGeom& g = geoms_[i];
  const Shape shape = ShapeOf(g.type);
  const int base = static_cast<int>(vertices_.size() / kVertexFloats);
  geom_base_[i] = base;
  // As mjr_render's matrices: translate(pos) * rotate(mat) * scale(size), normals by the
  // inverse transpose, rotate(mat) * scale(1 / size).
  const int mesh_id = MeshOf(g);
  // A model plane's grid is in its own units (mjr_render calls its list unscaled).
  const double scale[3] = {mesh_id >= kShapeCount ? 1.0 : g.size[0],
                           mesh_id >= kShapeCount ? 1.0 : g.size[1],
                           shape == kPlane ? 1.0 : g.size[2]};
  // A 2D texture as mjr_render maps it (render_gl3.c, settexture): GL_OBJECT_LINEAR texture
  // coordinates of the unit mesh's vertices, planes (0.5 r0, 0, 0, -0.5) for s and
  // (0, -0.5 r1, 0, -0.5) for t, r the material's texrepeat, times the size for texuniform
  // (Supported(): boxes only, whose mesh is in unit coordinates).
  float plane_s[2] = {0, 0}, plane_t[2] = {0, 0};
  if (Textured(g, *con_)) {
    float scl[2] = {g.texrepeat[0], g.texrepeat[1]};
    for (int k = 0; k < 2; ++k) {
      if (g.texuniform && g.size[k] > 0) scl[k] *= g.size[k];
    }
    plane_s[0] = static_cast<float>(0.5 * scl[0]);
    plane_s[1] = -0.5f;
    plane_t[0] = static_cast<float>(-0.5 * scl[1]);
    plane_t[1] = -0.5f;
  }
  const float* mesh = mesh_vertices_.data() + 6 * mesh_first_vertex_[mesh_id];
  for (int v = 0; v < mesh_vertex_count_[mesh_id]; ++v, mesh += 6) {
    float out[kVertexFloats];
    for (int row = 0; row < 3; ++row) {
      double p = g.pos[row], n = 0;
      for (int col = 0; col < 3; ++col) {
        p += g.mat[3 * row + col] * scale[col] * mesh[col];
        n += g.mat[3 * row + col] * mesh[3 + col] / std::max(std::abs(scale[col]), 1e-30);
      }
      out[row] = static_cast<float>(p);
      out[3 + row] = static_cast<float>(n);
    }
    std::memcpy(out + 6, g.rgba, 4 * sizeof(float));
    out[10] = g.emission;
    out[11] = g.specular;
    out[12] = g.shininess * 128.0f;
    out[13] = plane_s[0] * mesh[0] + plane_s[1];
    out[14] = plane_t[0] * mesh[1] + plane_t[1];
    vertices_.insert(vertices_.end(), out, out + kVertexFloats);
  }
  return base;
}

bool BatchedFaces::Prepare(bool clear_all, std::string* error) {
  Gl& gl = *gl_;
  while (glGetError() != GL_NO_ERROR) continue;
  // Without specular colour in any light, the variant without specular terms; the textured
  // variant beside it when a face draws a textured geom (made on the first such frame).
  bool specular = false;
  for (int i = 0; i < 3 * nlight_; ++i) specular = specular || light_specular_[i] > 0;
  bool textured = false;
  for (const Segment& seg : segments_) textured = textured || seg.texid >= 0;
  const int plain = specular ? 1 : 0;
  if (textured && programs_[plain + 2].id == 0 && !MakeProgram(plain, true, error)) {
    *error = "batched faces: the textured program: " + *error;
    return false;
  }
  frame_programs_[0] = plain;
  frame_programs_[1] = textured ? plain + 2 : -1;
  gl.bind_vertex_array(vao_);
  gl.bind_buffer(GL_ARRAY_BUFFER, vbo_);
  gl.buffer_data(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(float)),
                 vertices_.empty() ? nullptr : vertices_.data(), GL_STREAM_DRAW);
  gl.buffer_data(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(indices_.size() * sizeof(uint32_t)),
                 indices_.empty() ? nullptr : indices_.data(), GL_STREAM_DRAW);
  float ambient[3] = {global_ambient_, global_ambient_, global_ambient_};
  for (int i = 0; i < nlight_; ++i) {
    for (int k = 0; k < 3; ++k) ambient[k] += light_ambient_[3 * i + k];
  }
  for (int k = 1; k >= 0; --k) {  // the plain program current at the end
    if (frame_programs_[k] < 0) continue;
    const Program& p = programs_[frame_programs_[k]];
    gl.use_program(p.id);
    gl.uniform1i(p.nlight, nlight_);
    gl.uniform1f(p.global_ambient, global_ambient_);
    gl.uniform3fv(p.ambient, 1, ambient);
    gl.uniform3fv(p.light_ambient, kMaxLights, light_ambient_);
    gl.uniform3fv(p.light_diffuse, kMaxLights, light_diffuse_);
    gl.uniform3fv(p.light_specular, kMaxLights, light_specular_);
    if (p.tex >= 0) gl.uniform1i(p.tex, 0);
    face_uniforms_[k] = nullptr;
  }
  current_program_ = 0;
  gl.active_texture(GL_TEXTURE0);
  bound_texture_ = -1;
  blending_ = false;
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_BLEND);
  glDisable(GL_LIGHTING);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDepthRange(0, 1);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1);
  glDisable(GL_SCISSOR_TEST);
  if (clear_all) glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    std::ostringstream msg;
    msg << "batched faces: GL error 0x" << std::hex << e << " preparing the frame";
    *error = msg.str();
    Finish();
    return false;
  }
  return true;
}

void BatchedFaces::DrawFace(const Face& face, bool clear) {
  Gl& gl = *gl_;
  glViewport(face.left, face.bottom, face.width, face.height);
  // Each face starts opaque: with depth writes off, glClear would leave the depth buffer.
  if (blending_) {
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    blending_ = false;
  }
  if (clear) {
    glScissor(face.left, face.bottom, face.width, face.height);
    glEnable(GL_SCISSOR_TEST);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
  }
  if (face.segments == 0) return;
  float dirs[3 * kMaxLights];
  std::memcpy(dirs, light_dir_, sizeof(dirs));
  for (int i = 0; i < nlight_; ++i) {
    if (is_headlight_[i]) std::memcpy(dirs + 3 * i, face.headlight, 3 * sizeof(float));
  }
  for (int k = face.first_segment; k < face.first_segment + face.segments; ++k) {
    const Segment& seg = segments_[k];
    const int which = seg.texid >= 0 ? 1 : 0;
    const Program& p = programs_[frame_programs_[which]];
    if (which != current_program_) {
      gl.use_program(p.id);
      current_program_ = which;
    }
    if (face_uniforms_[which] != &face) {
      gl.uniform_matrix4fv(p.view_proj, 1, GL_FALSE, face.view_proj);
      gl.uniform3fv(p.eye, 1, face.eye);
      gl.uniform3fv(p.light_dir, kMaxLights, dirs);
      face_uniforms_[which] = &face;
    }
    if (seg.texid >= 0 && seg.texid != bound_texture_) {
      glBindTexture(GL_TEXTURE_2D, con_->texture[seg.texid]);
      bound_texture_ = seg.texid;
    }
    if (seg.blend != blending_) {
      if (seg.blend) {
        glEnable(GL_BLEND);
      } else {
        glDisable(GL_BLEND);
      }
      glDepthMask(seg.blend ? GL_FALSE : GL_TRUE);
      blending_ = seg.blend;
    }
    glDrawElements(GL_TRIANGLES, seg.count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(seg.first * sizeof(uint32_t)));
  }
}

void BatchedFaces::Finish() {
  Gl& gl = *gl_;
  if (bound_texture_ >= 0) glBindTexture(GL_TEXTURE_2D, 0);
  bound_texture_ = -1;
  if (blending_) {
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
  }
  blending_ = false;
  gl.bind_vertex_array(0);
  gl.bind_buffer(GL_ARRAY_BUFFER, 0);
  gl.use_program(0);
}

}  // namespace forager
