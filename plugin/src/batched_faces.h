// The spherical camera's own face renderer (CameraConfig::batched): draws the faces' geoms the
// way MuJoCo 2.2.2's mjr_render draws them, but each face in one draw call of the frame's
// transformed vertices, with only the triangles that face the eye and reach into the face's
// frustum, and a vertex stage without the specular terms when no light has specular colour.
// On llvmpipe a face's cost is its geometry (per triangle set up, per vertex lit) and its
// pixels; mjr_render also lights, clips and sets up the back and out-of-view halves of every
// geom before dropping them, one call and material a geom.
//
// What it reproduces of mjr_render (render_gl3.c, render_context.c), so that a face looks the
// same to a pixel (BatchedFacesTest: the thesis scenes' images are identical):
//   - the built-in meshes of MuJoCo's render context at the camera's slices and stacks: box
//     (numquads 1), closed cylinder (caps as fans of `stacks / 2` rings; the side as one ring
//     of quads, the same surface and shading as MuJoCo's `stacks` rings), sphere and ellipsoid
//     (poles as fans), and a plane as one quad;
//   - the fixed-function lighting of OpenGL's compatibility profile as MuJoCo sets it up: per
//     vertex, the material's ambient and diffuse the geom's rgba (GL_COLOR_MATERIAL), emission
//     rgba * emission, specular and shininess * 128 from the geom, normals renormalised, a
//     local viewer, no two-sided lighting, global ambient 0.3 only without lights, the colour
//     clamped per vertex and interpolated (smooth shading); directional lights only;
//   - glFrustum's projection of the face camera (mjvGLCamera), gluLookAt's view, back faces
//     culled, depth test LEQUAL with the geoms in mjr_render's order (the later wins a tie),
//     clear colour 0 0 0 0.
//   - transparent geoms (alpha < 0.995) as mjr_render draws them: after the opaque ones, by
//     distance to the eye less bounding radius, nearest first and then farthest first, alpha
//     blended, without depth writes (a tie in that distance may be ordered otherwise);
//   - 2D textures on boxes as mjr_render maps them (object-linear texture coordinates of the
//     unit box, texrepeat and texuniform; GL_MODULATE), sampled from the render context's own
//     texture objects, so with their filtering and mipmaps; a face draws its geoms in runs of
//     one texture, in mjr_render's order.
// What it does not draw (Supported() says no, and the renderer uses mjr_render for that
// frame): other textured geoms (cube textures, textures on other shapes), meshes, height
// fields, capsules, decor (lines, arrows, labels), spot and point lights, planes seen from
// behind or without a finite size.
//
// Internal to forager_plugin; needs the caller's OpenGL 3.3+ context current.
#ifndef FORAGER_PLUGIN_SRC_BATCHED_FACES_H_
#define FORAGER_PLUGIN_SRC_BATCHED_FACES_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace forager {

class BatchedFaces {
 public:
  // The quads mjr_render draws a model's plane geom with (render_context.c, makePlane: a grid
  // padded at the edges, in the plane's frame, not scaled): the grid lines along x and along y;
  // empty for a plane with an infinite side. One per plane geom of `m`, in geom order (the
  // plane's mjvGeom::dataid), from `m`'s sizes.
  struct PlaneGrid {
    std::vector<double> x, y;
  };
  static std::vector<PlaneGrid> PlaneGridsOf(const mjModel* m);

  // Whether mjr_render draws the geom as transparent (rgba alpha below 0.995): after the opaque
  // ones, blended, without depth writes.
  static bool IsTransparent(const mjvGeom& g);

  // Compiles the shaders and builds the meshes (the built-in shapes at `slices` and `stacks`,
  // the model's planes as `planes`); nullptr with *error naming the missing OpenGL entry point
  // or the shader problem.
  static std::unique_ptr<BatchedFaces> Create(int slices, int stacks,
                                              const std::vector<PlaneGrid>& planes,
                                              std::string* error);
  ~BatchedFaces();
  BatchedFaces(const BatchedFaces&) = delete;
  BatchedFaces& operator=(const BatchedFaces&) = delete;

  // Whether every geom and light of `scn` can be drawn by it, seen from each of the `neyes`
  // eyes (xyz each), with `con` the render context that holds the model's textures; else false
  // with *why naming the first geom or light that cannot.
  bool Supported(const mjvScene& scn, const mjrContext& con, const float* eyes, int neyes,
                 std::string* why) const;

  // One frame: Begin(), then AddFace() for every face in order (`geoms`: indices into
  // scn.geoms, in the order mjr_render would draw them), then Draw(), which draws face k after
  // calling bind(k) to make its target current (its framebuffer layer). `con` (its texture
  // objects) must outlive the frame.
  void Begin(const mjvScene& scn, const mjrContext& con);
  // `headlight_dir`: unit, towards the headlight (minus the face's forward axis); the
  // viewport's size and its bottom left corner in the target.
  void AddFace(const int* geoms, int count, const mjvGLCamera& camera,
               const float* headlight_dir, int width, int height, int left, int bottom);
  // `one_target`: all faces lie in the framebuffer bound now, which is cleared once, whole,
  // and bind is not called (no flush between faces); otherwise each face's viewport is
  // cleared after bind(k).
  template <typename Bind>
  bool Draw(bool one_target, Bind bind, std::string* error) {
    if (!Prepare(one_target, error)) return false;
    for (size_t k = 0; k < faces_.size(); ++k) {
      if (!one_target) bind(static_cast<int>(k));
      DrawFace(faces_[k], !one_target);
    }
    Finish();
    return true;
  }

 private:
  struct Gl;
  enum Shape { kBox, kCylinder, kSphere, kPlane, kShapeCount, kUnsupported = kShapeCount };
  struct Face {
    float view_proj[16];  // column-major, glFrustum * gluLookAt
    float eye[3];
    float headlight[3];   // unit, towards the headlight
    int width, height, left, bottom;
    int first_segment, segments;  // its runs in segments_
  };
  // A run of a face's triangles, indices [first, first + count) of the frame's index buffer,
  // with one texture (the render context's texture id) or none (-1).
  struct Segment {
    int first, count, texid;
    bool blend;  // a transparent geom's: alpha blending on, depth writes off
  };

  BatchedFaces() = default;
  bool Prepare(bool clear_all, std::string* error);
  void DrawFace(const Face& face, bool clear);
  void Finish();
  static Shape ShapeOf(int geom_type);
  // Whether mjr_render would texture the geom (a texture id and a context with textures).
  static bool Textured(const mjvGeom& g, const mjrContext& con);
  // Adds geom i's triangles that can show in the face, as a run of `blend` or not.
  void AddGeom(int i, const mjvGLCamera& cam, Face* face, bool blend);
  // The frame's vertices of scene geom i (world frame), made on its first use in a face.
  int WorldVertices(int i);

  std::unique_ptr<Gl> gl_;
  // A vertex stage variant and its uniforms (-1: not in it).
  struct Program {
    unsigned id = 0;
    int view_proj = -1, eye = -1, nlight = -1, light_dir = -1, light_ambient = -1,
        light_diffuse = -1, light_specular = -1, global_ambient = -1, ambient = -1, tex = -1;
  };
  // Without, with specular terms; the same, textured (made on the first textured frame).
  Program programs_[4];
  bool MakeProgram(int specular, bool textured, std::string* error);
  int frame_programs_[2] = {0, -1};  // this frame's plain and textured program (-1: none)
  int current_program_ = 0;          // while drawing: 0 plain, 1 textured
  const Face* face_uniforms_[2] = {nullptr, nullptr};  // the face whose uniforms each holds
  unsigned vao_ = 0, vbo_ = 0, ibo_ = 0;
  // The unit meshes: 6 floats a vertex (position, normal); each shape's indices.
  std::vector<float> mesh_vertices_;
  // Mesh k: the built-in shape k < kShapeCount (unit size, scaled by the geom's size), then
  // plane p's grid as mesh kShapeCount + p (in the plane's units).
  std::vector<std::vector<uint32_t>> mesh_indices_;
  std::vector<int> mesh_first_vertex_, mesh_vertex_count_;
  std::vector<bool> plane_finite_;   // per plane id: its grid exists
  int MeshOf(const mjvGeom& g) const;
  // Per frame.
  const mjvGeom* geoms_ = nullptr;  // the whole scene's, as at Begin()
  std::vector<int> geom_base_;      // per scene geom: its first vertex in vertices_, or -1
  std::vector<float> vertices_;     // kVertexFloats each: position, normal, rgba, material, st
  std::vector<uint32_t> indices_;   // every face's, one after the other
  std::vector<Face> faces_;
  std::vector<Segment> segments_;
  const mjrContext* con_ = nullptr;  // this frame's
  int bound_texture_ = -1;           // while drawing: the texture id bound, -1 none
  bool blending_ = false;            // while drawing: blending on
  std::vector<int> transparent_;     // scratch: a face's transparent geoms
  std::vector<std::pair<float, int>> transparent_order_;  // scratch: (distance, geom)
  std::vector<uint8_t> outcodes_;   // scratch: per vertex of a geom, the frustum sides it is out of
  int nlight_ = 0;
  bool is_headlight_[8] = {};
  float light_dir_[3 * 8] = {}, light_ambient_[3 * 8] = {}, light_diffuse_[3 * 8] = {},
        light_specular_[3 * 8] = {};
  float global_ambient_ = 0;
};

}  // namespace forager

#endif  // FORAGER_PLUGIN_SRC_BATCHED_FACES_H_
