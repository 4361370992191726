#include "render/mujoco_renderer.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <vector>

#include "core/error.hpp"

namespace rlrepro {

namespace {

// OSMesa is opened on the first render, not linked: linking it makes the dynamic loader map and
// relocate it and its LLVM on every start of every process (31 ms measured here: 36 ms for a
// program linking MuJoCo and OSMesa against 5 ms for MuJoCo alone), and training runs, tests and
// benchmarks never render. RTLD_GLOBAL, because MuJoCo's GL loader finds the GL functions of the
// current context through the OSMesa it looks up by name, as it did when the library was linked.
struct OsMesa {
  decltype(&OSMesaCreateContextExt) create_context_ext = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;

  static const OsMesa& get() {
    static const OsMesa api = open();
    return api;
  }

 private:
  static OsMesa open() {
    // The runtime package's name first, then the development link found at configure time.
    void* lib = nullptr;
    for (const char* name : {"libOSMesa.so.8", RLREPRO_OSMESA_LIBRARY, "libOSMesa.so"})
      if ((lib = dlopen(name, RTLD_NOW | RTLD_GLOBAL))) break;
    if (!lib) fail("render: cannot open OSMesa (libOSMesa.so.8; Debian package libosmesa6): ", dlerror());
    OsMesa api;
    api.create_context_ext = reinterpret_cast<decltype(&OSMesaCreateContextExt)>(symbol(lib, "OSMesaCreateContextExt"));
    api.make_current = reinterpret_cast<decltype(&OSMesaMakeCurrent)>(symbol(lib, "OSMesaMakeCurrent"));
    api.destroy_context = reinterpret_cast<decltype(&OSMesaDestroyContext)>(symbol(lib, "OSMesaDestroyContext"));
    return api;
  }
  static void* symbol(void* lib, const char* name) {
    void* f = dlsym(lib, name);
    if (!f) fail("render: OSMesa has no ", name);
    return f;
  }
};

// The process-wide software GL context. MuJoCo draws into its own offscreen framebuffer object,
// so the OSMesa colour buffer only has to exist; it is grown when a larger frame is asked for.
class GlContext {
 public:
  static GlContext& instance() {
    static GlContext ctx;
    return ctx;
  }
  std::mutex& mutex() { return mutex_; }

  void make_current(int width, int height) {
    if (!ctx_) {
      ctx_ = OsMesa::get().create_context_ext(OSMESA_RGBA, 24, 8, 0, nullptr);
      if (!ctx_) fail("render: OSMesaCreateContextExt failed (no software GL available)");
    }
    width = std::max(width, width_);
    height = std::max(height, height_);
    if (width != width_ || height != height_) buffer_.assign(size_t(width) * height * 4, 0);
    if (!OsMesa::get().make_current(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
      fail("render: OSMesaMakeCurrent failed for a ", width, "x", height, " buffer");
    width_ = width;
    height_ = height;
  }

 private:
  GlContext() = default;
  ~GlContext() {
    if (ctx_) OsMesa::get().destroy_context(ctx_);
  }
  std::mutex mutex_;
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace

struct MujocoRenderer::Impl {
  mjModel* model = nullptr;  // own copy: its offscreen size is raised to fit the requested frames
  mjData* data = nullptr;    // scratch copy of the caller's state (mjv_updateScene takes a non-const mjData)
  const mjModel* source = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  bool has_scene = false, has_context = false;
  std::vector<unsigned char> rgb;

  Impl() {
    mjv_defaultScene(&scene);
    mjv_defaultCamera(&camera);
    mjv_defaultOption(&option);
    mjr_defaultContext(&context);
  }
  ~Impl() {
    std::lock_guard<std::mutex> lock(GlContext::instance().mutex());
    if (has_context) mjr_freeContext(&context);
    if (has_scene) mjv_freeScene(&scene);
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }

  void prepare(const mjModel* m, int width, int height) {
    if (source != m) {  // first use, or a different model: start over
      if (has_context) mjr_freeContext(&context);
      if (has_scene) mjv_freeScene(&scene);
      if (data) mj_deleteData(data);
      if (model) mj_deleteModel(model);
      has_context = has_scene = false;
      model = mj_copyModel(nullptr, m);
      data = mj_makeData(model);
      if (!model || !data) fail("render: could not copy the MuJoCo model");
      mjv_makeScene(model, &scene, 2000);
      has_scene = true;
      source = m;
    }
    if (!has_context || model->vis.global.offwidth < width || model->vis.global.offheight < height) {
      if (has_context) mjr_freeContext(&context);
      model->vis.global.offwidth = std::max(model->vis.global.offwidth, width);
      model->vis.global.offheight = std::max(model->vis.global.offheight, height);
      mjr_makeContext(model, &context, mjFONTSCALE_100);
      has_context = true;
    }
  }
};

MujocoRenderer::MujocoRenderer() : impl_(std::make_unique<Impl>()) {}
MujocoRenderer::~MujocoRenderer() = default;

Image MujocoRenderer::render(const mjModel* m, const mjData* d, int width, int height,
                             const TrackingCamera& cam) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    fail("render: frame size ", width, "x", height, " is outside 1..8192");
  GlContext& gl = GlContext::instance();
  std::lock_guard<std::mutex> lock(gl.mutex());
  gl.make_current(width, height);
  Impl& s = *impl_;
  s.prepare(m, width, height);
  mj_copyData(s.data, s.model, d);

  s.camera.type = mjCAMERA_TRACKING;
  s.camera.trackbodyid = cam.body;
  s.camera.distance = cam.distance;
  s.camera.azimuth = cam.azimuth;
  s.camera.elevation = cam.elevation;
  mjv_updateScene(s.model, s.data, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  if (cam.lookat_z >= 0) {  // the scene's camera pose is derived from lookat: fix its height, redo
    s.camera.lookat[2] = cam.lookat_z;
    s.camera.type = mjCAMERA_FREE;
    mjv_updateScene(s.model, s.data, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  }

  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  if (s.context.currentBuffer != mjFB_OFFSCREEN) fail("render: MuJoCo offscreen buffer is not available");
  const mjrRect viewport = {0, 0, width, height};
  mjr_render(viewport, &s.scene, &s.context);
  s.rgb.resize(size_t(width) * height * 3);
  mjr_readPixels(s.rgb.data(), nullptr, viewport, &s.context);

  // OpenGL's rows start at the bottom; Image's at the top.
  Image image(width, height);
  const size_t row = size_t(width) * 3;
  for (int y = 0; y < height; ++y)
    std::memcpy(&image.rgb[size_t(y) * row], &s.rgb[size_t(height - 1 - y) * row], row);
  return image;
}

}  // namespace rlrepro
