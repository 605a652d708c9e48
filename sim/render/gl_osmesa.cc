// OSMesa back-end plug-in (libtb_gl_osmesa.so): a software (llvmpipe) compatibility-profile context.
// MuJoCo renders into its own framebuffer object, so the context's window buffer is a token 16x16 one.
#include <GL/osmesa.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "sim/render/gl_backend_abi.h"

namespace {

constexpr int kWindowSize = 16;

struct OsmesaContext {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> window;  // RGBA, kWindowSize^2
};

void SetError(char* err, size_t err_size, const char* what) {
  if (err != nullptr && err_size > 0) std::snprintf(err, err_size, "%s", what);
}

int MakeCurrent(void* handle, char* err, size_t err_size) {
  auto* c = static_cast<OsmesaContext*>(handle);
  if (c == nullptr || c->ctx == nullptr) {
    SetError(err, err_size, "OSMesa: null context");
    return 0;
  }
  if (OSMesaGetCurrentContext() == c->ctx) return 1;
  if (!OSMesaMakeCurrent(c->ctx, c->window.data(), GL_UNSIGNED_BYTE, kWindowSize, kWindowSize)) {
    SetError(err, err_size, "OSMesa: OSMesaMakeCurrent failed");
    return 0;
  }
  return 1;
}

void* Create(char* err, size_t err_size) {
  // MuJoCo needs the compatibility profile (a core profile fails with "ARB_framebuffer_object required").
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) {
    SetError(err, err_size, "OSMesa: OSMesaCreateContextAttribs (compatibility profile, RGBA, 24-bit depth) failed");
    return nullptr;
  }
  auto* c = new OsmesaContext;
  c->ctx = ctx;
  c->window.assign(4 * static_cast<size_t>(kWindowSize) * static_cast<size_t>(kWindowSize), 0);
  if (!MakeCurrent(c, err, err_size)) {
    OSMesaDestroyContext(ctx);
    delete c;
    return nullptr;
  }
  return c;
}

void Destroy(void* handle) {
  auto* c = static_cast<OsmesaContext*>(handle);
  if (c == nullptr) return;
  if (OSMesaGetCurrentContext() == c->ctx) {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  }
  OSMesaDestroyContext(c->ctx);
  delete c;
}

const char* GlString(void* handle, unsigned int which) {
  if (!MakeCurrent(handle, nullptr, 0)) return nullptr;
  return reinterpret_cast<const char*>(glGetString(static_cast<GLenum>(which)));
}

const TbGlBackendApi kApi = {
    TB_GL_BACKEND_ABI_VERSION, "osmesa", "OSMesaGetProcAddress", &Create, &MakeCurrent, &Destroy, &GlString};

}  // namespace

extern "C" __attribute__((visibility("default"))) const TbGlBackendApi* tb_gl_backend(void) { return &kApi; }
